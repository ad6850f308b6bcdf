/*  "Where can a person sit / lie down? Where could the robot sit?" on the office frame.

    swipl -p library=prolog queries/sit_and_lie.pl
*/
:- use_module(library(domus_queries)).
:- use_module(office_example).
:- initialization(main, main).

main :-
    office_map,
    forall(member(Agent, [person, robot]),
           forall(can_sit(Agent, F, P), format("~w can sit on ~w at ~q~n", [Agent, F, P]))),
    (   can_lie(person, F, P)
    ->  format("a person can lie on ~w at ~q~n", [F, P])
    ;   format("nowhere to lie down in this frame (no bed)~n", [])
    ),
    once(explain(can_sit(person, _, _))).
