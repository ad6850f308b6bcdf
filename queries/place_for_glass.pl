/*  "Where can I put a glass?" on the real office frame.

    swipl -p library=prolog queries/place_for_glass.pl      (DOMUS_LIB_DIR=build/lib if needed)
*/
:- use_module(library(domus_queries)).
:- use_module(office_example).
:- initialization(main, main).

main :-
    office_map,
    forall(place_for(glass, Surface, Point),
           format("glass on ~w at ~q~n", [Surface, Point])),
    once(explain(place_for(glass, _, _))).
