/*  The map follows moved furniture: the chair is moved by 0.3 m between two observations and
    stays one instance with an updated pose and its history.

    swipl -p library=prolog queries/moved_chair.pl
*/
:- use_module(library(domus_map)).
:- use_module(library(domus_queries)).
:- use_module(office_example).
:- initialization(main, main).

main :-
    office_map,
    map_pose(chair_2, P1, _),
    format("chair_2 at ~q~n", [P1]),
    office_move_chair(0.3, 0.0),
    map_last_observation(N),
    map_updates(N, Ups),
    format("observation ~d: ~q~n", [N, Ups]),
    map_pose_history(chair_2, H),
    format("chair_2 history: ~q~n", [H]),
    forall(can_sit(person, F, P), format("a person can sit on ~w at ~q~n", [F, P])).
