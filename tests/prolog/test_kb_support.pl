/*  Support for the knowledge-base tests (test_kb*.plt, test_map*.plt, test_queries*.plt):
    synthetic base-frame scenes written as ASCII PCD files, then extracted by the real
    pipeline (domus_scene/3 with frame(base)), and recognition/2 terms built by hand from the
    extracted components (recognition is another issue; these tests give the class).

    Scenes are lists of parts, sampled on a regular grid (no randomness except the seeded
    bumps of a mattress):
      floor(X0, Y0, X1, Y1)                    z = 0
      box_top(X0, Y0, X1, Y1, Z)               a horizontal board
      bumpy_top(X0, Y0, X1, Y1, Z, Amp)        a mattress: z + Amp * bumps
      cylinder(X, Y, R, Z0, Z1)                a leg, a cup (wall and lid)
      wall_x(X, Y0, Y1, Z0, Z1)                a vertical plane x = X (a backrest, a bed side)
*/
:- module(test_kb_support,
          [ kb_test_root/1,
            write_scene_pcd/3,          % +File, +Parts, +SpacingM
            scene_from_parts/4,         % +Parts, -Cloud, -Scene, +SpacingM
            horizontal_at/3,            % +Scene, +HeightM, -Component
            furniture_term/4,           % +Id, +Class, +Component, -Furniture
            recognition_of/3,           % +Scene, +Furniture, -Recognition
            tmp_kb_file/2               % +Name, -Path
          ]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(random)).
:- use_module(library(filesex)).
:- use_module(library(domus)).

:- dynamic root_dir/1.
:- prolog_load_context(directory, Dir),
   file_directory_name(Dir, Tests),
   file_directory_name(Tests, Root),
   retractall(root_dir(_)),
   assertz(root_dir(Root)).

kb_test_root(R) :- root_dir(R).

% A file in build/test-kb/<pid>/ (one directory per process: ctest -j runs suites at once).
tmp_kb_file(Name, Path) :-
    root_dir(Root),
    current_prolog_flag(pid, Pid),
    atomic_list_concat([Root, 'build', 'test-kb', Pid], /, Dir),
    (   exists_directory(Dir)
    ->  true
    ;   make_directory_path(Dir),
        at_halt(catch(delete_directory_and_contents(Dir), _, true))
    ),
    atomic_list_concat([Dir, Name], /, Path).

write_scene_pcd(File, Parts, Step) :-
    set_random(seed(42)),
    findall(X-Y-Z, ( member(P, Parts), part_point(P, Step, X, Y, Z) ), Pts),
    length(Pts, N),
    setup_call_cleanup(
        open(File, write, Out),
        ( format(Out, "# .PCD v0.7 - synthetic Domus KB test scene~n", []),
          format(Out, "VERSION 0.7~nFIELDS x y z~nSIZE 4 4 4~nTYPE F F F~nCOUNT 1 1 1~n", []),
          format(Out, "WIDTH ~d~nHEIGHT 1~nVIEWPOINT 0 0 0 1 0 0 0~nPOINTS ~d~nDATA ascii~n", [N, N]),
          forall(member(X-Y-Z, Pts), format(Out, "~4f ~4f ~4f~n", [X, Y, Z])) ),
        close(Out)).

range(A, B, S, V) :-
    N is floor((B - A) / S + 1e-9),
    between(0, N, I),
    V is A + I * S.

part_point(floor(X0, Y0, X1, Y1), S0, X, Y, 0.0) :-
    S is S0 * 2,
    range(X0, X1, S, X), range(Y0, Y1, S, Y).
part_point(box_top(X0, Y0, X1, Y1, Z), S, X, Y, Z) :-
    range(X0, X1, S, X), range(Y0, Y1, S, Y).
part_point(bumpy_top(X0, Y0, X1, Y1, Z0, Amp), S, X, Y, Z) :-
    range(X0, X1, S, X), range(Y0, Y1, S, Y),
    random(U),
    Z is Z0 + Amp * (sin(X * 9) * cos(Y * 7) + 0.6 * (U - 0.5)).
part_point(cylinder(CX, CY, R, Z0, Z1), S, X, Y, Z) :-
    Steps is max(12, round(2 * pi * R / S)),
    (   between(1, Steps, K),
        A is 2 * pi * K / Steps,
        X is CX + R * cos(A), Y is CY + R * sin(A),
        range(Z0, Z1, S, Z)
    ;   range(0.0, R, S, RR), RR < R,
        K2 is max(1, round(2 * pi * RR / S)),
        between(1, K2, K),
        A is 2 * pi * K / K2,
        X is CX + RR * cos(A), Y is CY + RR * sin(A), Z = Z1
    ).
part_point(wall_x(X, Y0, Y1, Z0, Z1), S, X, Y, Z) :-
    range(Y0, Y1, S, Y), range(Z0, Z1, S, Z).

scene_from_parts(Parts, Cloud, Scene, Step) :-
    tmp_kb_file('scene.pcd', F),
    write_scene_pcd(F, Parts, Step),
    domus_load_cloud(F, Cloud),
    delete_file(F),
    domus_scene(Cloud, Scene, [frame(base), adapt_density(false)]).

%!  horizontal_at(+Scene, +H, -Component): the largest horizontal within 5 cm of H.
horizontal_at(scene(_, _, Cs, _), H, C) :-
    findall(A-C0, ( member(C0, Cs), C0 = component(_, horizontal, P),
                    memberchk(height(H0), P), abs(H0 - H) < 0.05,
                    memberchk(area(A), P) ), L),
    L \== [],
    max_member(_-C, L).

furniture_term(Id, Class, C, furniture(Id, Class, 0.9,
                                       [ view(full), main(CId), matches([]),
                                         position(P), yaw(0.0),
                                         candidates([candidate(Class, 0.9)]),
                                         components([C]) ])) :-
    C = component(CId, _, Props),
    memberchk(center(P), Props).

recognition_of(Scene, Furniture, recognition(Scene, Furniture)).
