/*  "Which surfaces can hold things, which are free, what stands on the desk?"

    swipl -p library=prolog queries/surfaces.pl
*/
:- use_module(library(domus_queries)).
:- use_module(library(domus_map)).
:- use_module(office_example).
:- initialization(main, main).

main :-
    office_map,
    forall(supporting_surface(S),
           ( surface_flatness(S, FD),
             format("supporting surface ~w (flatness ~3f m)~n", [S, FD]) )),
    forall(free_surface(S, A), format("free: ~w, ~3f m^2~n", [S, A])),
    aggregate_all(count, stands_on(dining_table_1, _), N),
    format("~d things stand on the desk; the largest:~n", [N]),
    forall(limit(3, stands_on(dining_table_1, T)), format("  ~q~n", [T])).
