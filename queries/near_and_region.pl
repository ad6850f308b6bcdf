/*  "What furniture is within 1 m of the desk's corner? What is in this part of the room?"

    swipl -p library=prolog queries/near_and_region.pl
*/
:- use_module(library(domus_queries)).
:- use_module(office_example).
:- initialization(main, main).

main :-
    office_map,
    forall(furniture_near(point(2.5, 1.2, 0.0), 1.0, I, D),
           format("~w is ~3f m from (2.5, 1.2)~n", [I, D])),
    forall(furniture_in_region(box(1.5, 0.0, 3.5, 2.0), I),
           format("~w is in the region x 1.5..3.5, y 0..2~n", [I])).
