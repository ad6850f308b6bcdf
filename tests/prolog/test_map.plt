/*  Tests of the world map (prolog/domus_map.pl): instance matching, missing/removed,
    persistence (including a kill -9 in the middle of updates), snapshot, clear.

    Run:  DOMUS_LIB_DIR=build/lib scripts/run-plunit tests/prolog/test_map.plt
*/
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(process)).
:- use_module(library(readutil)).
:- use_module(library(filesex)).
:- prolog_load_context(directory, Dir),
   file_directory_name(Dir, Tests),
   file_directory_name(Tests, Root),
   atomic_list_concat([Root, prolog], /, Lib),
   (   user:file_search_path(library, Lib) -> true
   ;   asserta(user:file_search_path(library, Lib))
   ).
:- use_module(library(domus)).
:- use_module(library(domus_kb)).
:- use_module(library(domus_map)).
:- use_module(test_kb_support).

% A chair: a seat at 0.45 m with four legs and a backrest, around (X, Y).
chair_parts(X, Y, [ box_top(X0, Y0, X1, Y1, 0.45),
                    cylinder(X0, Y0, 0.015, 0.0, 0.44), cylinder(X1, Y0, 0.015, 0.0, 0.44),
                    cylinder(X0, Y1, 0.015, 0.0, 0.44), cylinder(X1, Y1, 0.015, 0.0, 0.44),
                    wall_x(XB, Y0, Y1, 0.46, 0.9) ]) :-
    X0 is X - 0.22, X1 is X + 0.22, Y0 is Y - 0.22, Y1 is Y + 0.22, XB is X1 + 0.02.

% chair_recognition(+X, +Y, -Recognition, -Cloud): a real extraction of a synthetic chair
% scene, the seat recognised (by hand) as a chair.
chair_recognition(X, Y, Rec, Cloud) :-
    chair_parts(X, Y, Chair),
    scene_from_parts([floor(0.0, -2.0, 4.0, 2.0)|Chair], Cloud, Scene, 0.01),
    horizontal_at(Scene, 0.45, Seat),
    furniture_term(f0, chair, Seat, F),
    recognition_of(Scene, [F], Rec).

% A hand-written recognition (no cloud) of one piece of furniture at (X, Y, Z).
hand_recognition(Class, X, Y, Z, recognition(scene(T, identity, [C], []), [F])) :-
    T = [1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,0.0,0.0,1.0],
    X0 is X - 0.2, X1 is X + 0.2, Y0 is Y - 0.2, Y1 is Y + 0.2,
    C = component(h0, horizontal,
                  [ points(1000), height(Z), height_dev(0.003), area(0.16),
                    center(point(X, Y, Z)), z_min(Z), z_max(Z),
                    pca_values([0.01, 0.01, 0.0]),
                    pca_vectors([[1.0,0.0,0.0],[0.0,1.0,0.0],[0.0,0.0,1.0]]),
                    footprint([X0-Y0, X1-Y0, X1-Y1, X0-Y1]) ]),
    furniture_term(f0, Class, C, F).

fresh :-
    map_detach,
    map_clear,
    kb_reset_settings.

:- begin_tests(map_instances, [setup(fresh), cleanup(fresh)]).

test(chair_moved_stays_one_instance, [setup(fresh)]) :-
    chair_recognition(2.0, 0.0, R1, C1),
    perceive(R1, identity, [cloud(C1)]),
    findall(I, map_instance(I, chair, present), [Id]),
    map_pose(Id, point(X1, Y1, _), _),
    assertion(abs(X1 - 2.0) < 0.03), assertion(abs(Y1) < 0.03),
    chair_recognition(2.3, 0.2, R2, C2),               % moved by 0.36 m < gate 0.5 m
    perceive(R2, identity, [cloud(C2)]),
    findall(I, map_instance(I, chair, _), Ids),
    assertion(Ids == [Id]),
    map_pose(Id, point(X2, Y2, _), _),
    assertion(abs(X2 - 2.3) < 0.03), assertion(abs(Y2 - 0.2) < 0.03),
    map_pose_history(Id, [pose(1, P1, _), pose(2, P2, _)]),
    assertion(P1 = point(X1, Y1, _)), assertion(P2 = point(X2, Y2, _)),
    map_updates(2, Ups),
    memberchk(updated(Id, D), Ups), assertion(abs(D - 0.3606) < 0.03),
    map_surface(Id, Id, Props),
    assertion(memberchk(role(seat_part), Props)),
    assertion(memberchk(occupancy(_), Props)).

test(moved_beyond_gate_is_new_and_old_goes_missing_then_removed, [setup(fresh)]) :-
    hand_recognition(chair, 2.0, 0.0, 0.45, R1),
    perceive(R1, identity, [view(all)]),
    hand_recognition(chair, 3.0, 0.0, 0.45, R2),       % 1 m away: beyond the gate
    perceive(R2, identity, [view(all)]),
    findall(I-S, map_instance(I, chair, S), L20), msort(L20, L2),
    assertion(L2 == [chair_1-present, chair_2-present]),
    map_updates(2, U2), assertion(memberchk(unseen(chair_1, 1), U2)),
    perceive(R2, identity, [view(all)]),               % unseen twice: missing (missing_after 2)
    assertion(map_instance(chair_1, chair, missing)),
    perceive(R2, identity, [view(all)]),
    perceive(R2, identity, [view(all)]),               % unseen 4 times: removed (remove_after 4)
    assertion(\+ map_instance(chair_1, _, _)),
    map_updates(5, U5), assertion(memberchk(removed(chair_1), U5)),
    assertion(map_instance(chair_2, chair, present)).

test(not_expected_in_view_is_not_counted, [setup(fresh)]) :-
    hand_recognition(table, 2.0, 0.0, 0.75, R1),
    perceive(R1, identity, []),
    % The robot turned by 180 degrees: the table is behind it, so it is not missed.
    Turned = [-1.0,0.0,0.0,0.0, 0.0,-1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,0.0,0.0,1.0],
    recognition_empty(E),
    forall(between(1, 5, _), perceive(E, Turned, [])),
    assertion(map_instance(table_1, table, present)),
    once(map_instance_property(table_1, unseen(U))), assertion(U == 0),
    % Facing it again (identity, x forward for a base-frame scene), unseen it is counted.
    perceive(E, identity, []),
    once(map_instance_property(table_1, unseen(U1))), assertion(U1 == 1).

% A chest seen with its top, then from its front only (rule 26: main_seen(false), no
% horizontal component): the second observation moves the pose and keeps the top's surface.
test(a_front_only_observation_keeps_the_surfaces, [setup(fresh)]) :-
    hand_recognition(chest_of_drawers, 3.0, 0.0, 0.9, R1),
    perceive(R1, identity, []),
    assertion(map_surface(chest_of_drawers_1, chest_of_drawers_1, _)),
    T = [1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,1.3, 0.0,0.0,0.0,1.0],
    V = component(v0, vertical, [ points(5000), height(0.5), height_dev(0.23), area(0.7),
                                  center(point(2.8, 0.0, 0.5)), z_min(0.1), z_max(0.9),
                                  normal_xy(-1.0-0.0), footprint([2.8-(-0.4), 2.8-0.4]) ]),
    F = furniture(f0, chest_of_drawers, 0.65,
                  [ view(front_left), main(v0), main_seen(false), matches([match(front, v0, 0.95)]),
                    position(point(3.05, 0.0, 0.9)), yaw(3.14159), candidates([]),
                    components([V]) ]),
    perceive(recognition(scene(T, given, [V], []), [F]), identity, []),
    findall(I, map_instance(I, chest_of_drawers, present), [Id]),
    assertion(Id == chest_of_drawers_1),
    map_pose(Id, point(X, _, _), _),
    assertion(abs(X - 3.05) < 1e-6),
    assertion(map_surface(chest_of_drawers_1, chest_of_drawers_1, _)).

test(same_class_only, [setup(fresh)]) :-
    hand_recognition(chair, 2.0, 0.0, 0.45, R1),
    perceive(R1, identity, [view(none)]),
    hand_recognition(centre_table, 2.1, 0.0, 0.45, R2),
    perceive(R2, identity, [view(none)]),
    findall(C, map_instance(_, C, present), Cs), msort(Cs, S),
    assertion(S == [centre_table, chair]).

test(map_from_base_moves_detections, [setup(fresh)]) :-
    hand_recognition(chair, 1.0, 0.0, 0.45, R),
    % the robot stands at (5, 2), turned by 90 degrees: base x is map y
    M = [0.0,-1.0,0.0,5.0, 1.0,0.0,0.0,2.0, 0.0,0.0,1.0,0.0, 0.0,0.0,0.0,1.0],
    perceive(R, M, []),
    map_pose(chair_1, point(X, Y, Z), Yaw),
    assertion(abs(X - 5.0) < 1e-9), assertion(abs(Y - 3.0) < 1e-9), assertion(abs(Z - 0.45) < 1e-9),
    assertion(abs(Yaw - pi/2) < 1e-9),
    map_robot_position(P), assertion(P == point(5.0, 2.0, 0.0)).

% Both frames have the floor at z = 0: a pose's z translation within 5 cm is drift, taken as 0
% (heights stay those the scene measured); a larger one is the pose of a frame above the floor
% (base_link), refused: it moved every height and lost the tables and seats to the queries.
test(map_from_base_keeps_the_floor, [setup(fresh)]) :-
    hand_recognition(chair, 1.0, 0.0, 0.45, R),
    perceive(R, [1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.03, 0.0,0.0,0.0,1.0], []),
    map_pose(chair_1, point(_, _, Z), _), assertion(abs(Z - 0.45) < 1e-9),
    map_robot_position(P), assertion(P == point(0.0, 0.0, 0.0)),
    Low = [1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,-0.05, 0.0,0.0,0.0,1.0],   % the bound itself
    perceive(R, Low, []),
    map_pose(chair_1, point(_, _, Z2), _), assertion(abs(Z2 - 0.45) < 1e-9),
    High = [1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.051, 0.0,0.0,0.0,1.0],
    catch(perceive(R, High, []), E, true),
    assertion(subsumes_term(error(domain_error(map_from_base, High), context(perceive/3, _)), E)),
    map_last_observation(N), assertion(N == 2),
    % a SLAM that drifts more: the setting
    setup_call_cleanup(kb_set_setting(max_floor_offset, 0.2),
                       perceive(R, High, []),
                       kb_set_setting(max_floor_offset, 0.05)),
    map_pose(chair_1, point(_, _, Z3), _), assertion(abs(Z3 - 0.45) < 1e-9).

test(bad_input, [setup(fresh)]) :-
    hand_recognition(chair, 1.0, 0.0, 0.45, R),
    catch(perceive(R, [1,2,3], []), E1, true),
    assertion(E1 = error(domain_error(map_from_base, _), _)),
    catch(perceive(R, identity, [speed(3)]), E2, true),
    assertion(E2 = error(domain_error(perceive_option, speed(3)), _)),
    catch(perceive(nonsense, identity, []), E3, true),
    assertion(E3 = error(type_error(recognition, nonsense), _)),
    Tilted = [1.0,0.0,0.0,0.0, 0.0,0.0,-1.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,0.0,1.0],
    catch(perceive(R, Tilted, []), E4, true),
    assertion(E4 = error(domain_error(map_from_base, _), _)),
    catch(perceive(R, identity, [gate(-1)]), E7, true),          % option values: the setting's range
    assertion(E7 = error(domain_error(gate, -1), context(perceive/3, _))),
    catch(perceive(R, identity, [missing_after(2.5)]), E8, true),
    assertion(E8 = error(type_error(integer, 2.5), _)),
    catch(perceive(R, identity, [cell(fine)]), E9, true),
    assertion(E9 = error(type_error(number, fine), _)),
    assertion(\+ map_instance(_, _, _)),
    catch(map_attach('x.db', [speed(1)]), E5, true),
    assertion(E5 = error(domain_error(map_attach_option, speed(1)), _)),
    catch(map_attach('x.db', [sync(sometimes)]), E6, true),
    assertion(E6 = error(domain_error(sync, sometimes), _)).

:- end_tests(map_instances).

recognition_empty(recognition(scene(T, identity, [], []), [])) :-
    T = [1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,0.0,0.0,1.0].

% map_changes_since/2: what a cache keyed by the map's generation must look at again.
:- begin_tests(map_changes, [setup(fresh), cleanup(fresh)]).

empty_view(Pose) :-
    perceive(recognition(scene([1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,0.0,0.0,1.0],
                               identity, [], []), []),
             Pose, [view(none)]).

test(changes_name_the_instances_touched, [setup(fresh)]) :-
    map_generation(G0),
    hand_recognition(chair, 1.0, 0.0, 0.45, RA),
    perceive(RA, identity),
    map_generation(G1),
    assertion(G1 > G0),
    map_changes_since(G0, C1),
    assertion(C1 == [chair_1]),
    hand_recognition(dining_table, 3.0, 2.0, 0.75, RB),
    perceive(RB, identity, [view(none)]),            % the chair is not expected in view
    map_generation(G2),
    map_changes_since(G1, C2),
    assertion(C2 == [dining_table_1]),
    map_changes_since(G0, C02),
    assertion(C02 == [chair_1, dining_table_1]),
    empty_view([1,0,0,5.0, 0,1,0,0, 0,0,1,0, 0,0,0,1]),  % nothing seen, nothing missed
    map_changes_since(G2, C3),
    assertion(C3 == []),
    map_generation(G3),
    assertion(map_changes_since(G3, [])),
    % seen again (matched), and a miss with view(all): both instances change
    perceive(RA, identity, [view(all), missing_after(5), remove_after(9)]),
    map_changes_since(G3, C4),
    assertion(C4 == [chair_1, dining_table_1]).

test(a_reset_cannot_be_told_apart, [setup(fresh)]) :-
    hand_recognition(chair, 1.0, 0.0, 0.45, RA),
    perceive(RA, identity),
    map_generation(G0),
    map_clear,
    assertion(\+ map_changes_since(G0, _)),          % cleared: start again
    map_generation(G1),
    assertion(map_changes_since(G1, [])),             % from the cleared map on: complete
    perceive(RA, identity),
    assertion(map_changes_since(G1, [chair_1])),
    map_generation(G2),
    catch(map_changes_since(G2 + 1, _), E0, true),    % not an integer
    assertion(E0 = error(type_error(integer, G2 + 1), _)),
    G3 is G2 + 1,
    assertion(\+ map_changes_since(G3, _)),          % a generation still to come
    assertion(\+ map_changes_since(-5, _)),          % one that never was (it gave everything)
    catch(map_changes_since(_, _), E, true),
    assertion(E = error(instantiation_error, _)).

test(the_log_keeps_1000_generations, [setup(fresh)]) :-
    hand_recognition(chair, 1.0, 0.0, 0.45, RA),
    perceive(RA, identity),
    map_generation(G0),
    forall(between(1, 1000, _), empty_view(identity)),
    assertion(\+ map_changes_since(G0, _)),           % too old to tell
    G1 is G0 + 1,
    assertion(map_changes_since(G1, [])),
    aggregate_all(count, domus_map:st_touched(_, _), N),
    assertion(N =:= 0).                               % chair_1's entry was trimmed

:- end_tests(map_changes).

:- begin_tests(map_persistence, [setup(fresh), cleanup(fresh)]).

journal(Name, F) :-
    tmp_kb_file(Name, F),
    (   exists_file(F) -> delete_file(F) ; true ),
    atom_concat(F, '.partial', P),
    (   exists_file(P) -> delete_file(P) ; true ).

test(reload_after_detach, [setup(fresh)]) :-
    journal('reload.db', F),
    map_attach(F),
    hand_recognition(chair, 1.0, 0.0, 0.45, R1), perceive(R1, identity, []),
    hand_recognition(chair, 1.2, 0.0, 0.45, R2), perceive(R2, identity, []),
    map_detach,
    assertion(\+ map_instance(_, _, _)),
    map_attach(F),
    map_pose_history(chair_1, H),
    assertion(length(H, 2)),
    map_pose(chair_1, point(X, _, _), _), assertion(abs(X - 1.2) < 1e-9),
    map_detach.

% A journal is one process's: a lock of a live other process refuses the attach and leaves the
% map as it was; the lock of a process that is gone is taken over; map_detach releases it.
test(journal_lock, [setup(fresh)]) :-
    journal('locked.db', F),
    atom_concat(F, '.lock', Lock),
    setup_call_cleanup(open(Lock, write, S1), format(S1, "pid(1).~n", []), close(S1)),  % init: alive
    catch(map_attach(F), E, true),
    assertion(subsumes_term(error(permission_error(attach, map_journal, _), context(map_attach/2, _)), E)),
    assertion(\+ map_attached(_)),
    process_create(path(true), [], [process(Pid)]),
    process_wait(Pid, _),                                  % a process that is gone
    setup_call_cleanup(open(Lock, write, S2), format(S2, "pid(~d).~n", [Pid]), close(S2)),
    map_attach(F),
    read_file_to_terms(Lock, [pid(Holder, _)], []),
    current_prolog_flag(pid, Me),
    assertion(Holder == Me),
    map_attach(F),                                         % again, by the holder: fine
    map_detach,
    assertion(\+ exists_file(Lock)).

% The lock records its process's start time: a live process of that pid started at another
% time reused the pid (a lock left by a kill, then a reboot) and holds nothing.
test(journal_lock_of_a_reused_pid_is_taken_over, [setup(fresh)]) :-
    journal('reused.db', F),
    atom_concat(F, '.lock', Lock),
    domus_map:process_start(1, Start1),
    assertion(integer(Start1)),
    setup_call_cleanup(open(Lock, write, S1), format(S1, "~q.~n", [pid(1, Start1)]), close(S1)),
    catch(map_attach(F), E, true),                         % init, as it started: alive
    assertion(subsumes_term(error(permission_error(attach, map_journal, _), _), E)),
    Other is Start1 + 12345,
    setup_call_cleanup(open(Lock, write, S2), format(S2, "~q.~n", [pid(1, Other)]), close(S2)),
    map_attach(F),                                         % pid 1, but another process
    current_prolog_flag(pid, Me),
    domus_map:process_start(Me, MyStart),
    read_file_to_terms(Lock, [Written], []),
    assertion(Written == pid(Me, MyStart)),
    map_detach.

% A stale lock naming this process's pid (a container restarted after a kill -9 gives the same
% pid) with another start time is rewritten, not adopted (a second process could then take the
% journal over); a journal under a second name (a symbolic link) is the same journal.
test(journal_lock_of_our_pid_from_before_is_rewritten, [setup(fresh)]) :-
    journal('own_pid.db', F),
    atom_concat(F, '.lock', Lock),
    current_prolog_flag(pid, Me),
    setup_call_cleanup(open(Lock, write, S), format(S, "~q.~n", [pid(Me, 12345)]), close(S)),
    map_attach(F),
    domus_map:process_start(Me, MyStart),
    read_file_to_terms(Lock, [Written], []),
    assertion(Written == pid(Me, MyStart)),
    map_detach,
    atom_concat(F, '.link', Link),
    catch(delete_file(Link), _, true),
    format(atom(Cmd), "ln -s ~w ~w", [F, Link]), shell(Cmd),
    domus_map:journal_path(Link, Resolved),
    assertion(Resolved == F),
    delete_file(Link).

% A snapshot never replaces a journal that is attached: this process's own (the events written
% after it would be lost: map_compact/0 is for that) or a running other process's.
test(snapshot_refuses_an_attached_journal, [setup(fresh)]) :-
    journal('own.db', F),
    map_attach(F),
    hand_recognition(chair, 1.0, 0.0, 0.45, R1), perceive(R1, identity, []),
    size_file(F, Size),
    catch(map_snapshot(F), E1, true),
    assertion(subsumes_term(error(permission_error(replace, map_journal, _), context(map_snapshot/1, _)), E1)),
    assertion(size_file(F, Size)),
    map_detach,
    journal('theirs.db', G),
    map_snapshot(G),                                       % a journal of one checkpoint
    size_file(G, SizeG),
    atom_concat(G, '.lock', Lock),
    setup_call_cleanup(open(Lock, write, S), format(S, "pid(1).~n", []), close(S)),  % init holds it
    catch(map_snapshot(G), E2, true),
    assertion(subsumes_term(error(permission_error(replace, map_journal, _), context(map_snapshot/1, _)), E2)),
    assertion(size_file(G, SizeG)),
    delete_file(Lock).

test(snapshot_and_compact, [setup(fresh)]) :-
    journal('compact.db', F),
    journal('snapshot.db', S),
    map_attach(F),
    forall(between(1, 5, K), ( X is 1.0 + K * 0.05,
                               hand_recognition(chair, X, 0.0, 0.45, R),
                               perceive(R, identity, []) )),
    map_snapshot(S),
    map_compact,
    size_file(F, _),
    map_detach,
    map_attach(F),
    map_pose_history(chair_1, H1), assertion(length(H1, 5)),
    hand_recognition(chair, 1.3, 0.0, 0.45, R6), perceive(R6, identity, []),
    map_last_observation(N), assertion(N == 6),
    map_detach,
    map_attach(S),
    map_pose_history(chair_1, H2), assertion(length(H2, 5)),
    map_clear,
    assertion(\+ map_instance(_, _, _)),
    map_detach,
    map_attach(S),
    assertion(\+ map_instance(_, _, _)),
    map_detach.

test(incomplete_last_line_is_dropped, [setup(fresh)]) :-
    journal('partial.db', F),
    map_attach(F),
    hand_recognition(chair, 1.0, 0.0, 0.45, R1), perceive(R1, identity, []),
    map_detach,
    setup_call_cleanup(open(F, append, Out),
                       format(Out, "assert(event(2, 1.0, observation([1.0,0", []),
                       close(Out)),
    map_attach(F),
    map_last_observation(N), assertion(N == 1),
    atom_concat(F, '.partial', P),
    assertion(exists_file(P)),
    hand_recognition(chair, 1.1, 0.0, 0.45, R2), perceive(R2, identity, []),
    map_detach,
    map_attach(F),
    map_last_observation(N2), assertion(N2 == 2),
    map_detach.

% The child perceives a real extracted scene (with its cloud, so each journal line carries
% occupancy grids and is several kB: kills land in the middle of writes), printing ACK N after
% each perceive/3 returned.  It is killed with SIGKILL after some ACKs; every ACKed update must
% be in the reloaded journal.
child_program(File, Program) :-
    kb_test_root(Root),
    format(string(Program),
           "use_module(library(domus)), use_module(library(domus_map)), \c
            use_module('~w/tests/prolog/test_kb_support'), \c
            map_attach('~w'), \c
            scene_from_parts([floor(0.0,-2.0,4.0,2.0), box_top(1.5,-0.5,2.5,0.5,0.75), \c
                              cylinder(2.0,0.0,0.04,0.75,0.85)], C, S, 0.01), \c
            horizontal_at(S, 0.75, H), furniture_term(f0, dining_table, H, F), \c
            recognition_of(S, [F], R), \c
            forall(between(1, 100000, K), \c
                   ( perceive(R, identity, [cloud(C)]), format('ACK ~~d~~n', [K]), flush_output ))",
           [Root, File]).

test(kill_9_loses_no_acknowledged_update, [setup(fresh)]) :-
    journal('kill.db', F),
    child_program(F, Prog),
    kb_test_root(Root),
    atomic_list_concat([Root, prolog], /, Lib),
    atom_concat('library=', Lib, Lib1),
    process_create(path(swipl),
                   ['-q', '-p', Lib1, '-g', Prog, '-t', halt],
                   [stdout(pipe(Out)), stderr(null), process(Pid)]),
    read_acks(Out, 25, [], Acks0),              % wait for 25 acknowledgements
    process_kill(Pid, 9),
    read_rest_acks(Out, Acks0, Acks),           % any printed before the kill landed
    close(Out),
    process_wait(Pid, Status),
    assertion(Status == killed(9)),
    max_list(Acks, MaxAck),
    assertion(MaxAck >= 25),
    map_attach(F),
    map_last_observation(N),
    assertion(N >= MaxAck),
    forall(between(1, MaxAck, K), assertion(map_observation(K, _))),
    map_pose_history(dining_table_1, H),
    length(H, NH),
    assertion(NH >= MaxAck),
    map_surface(dining_table_1, _, Props),
    assertion(memberchk(occupancy(_), Props)),
    map_detach.

read_acks(_, 0, Acks, Acks) :- !.
read_acks(In, K, Acks0, Acks) :-
    read_line_to_string(In, L),
    (   L == end_of_file
    ->  Acks = Acks0
    ;   split_string(L, " ", "", ["ACK", NS]), number_string(N, NS)
    ->  K1 is K - 1,
        read_acks(In, K1, [N|Acks0], Acks)
    ;   read_acks(In, K, Acks0, Acks)
    ).

read_rest_acks(In, Acks0, Acks) :-
    read_line_to_string(In, L),
    (   L == end_of_file
    ->  Acks = Acks0
    ;   split_string(L, " ", "", ["ACK", NS]), number_string(N, NS)
    ->  read_rest_acks(In, [N|Acks0], Acks)
    ;   Acks = Acks0                             % a line cut by the kill: not an ACK
    ).

:- end_tests(map_persistence).

% Bad input the fuzzing found: every transform the map accepts is one rigid motion (one
% check, check_pose/3), and a map file that exists is a regular file.
:- begin_tests(map_bad_input, [setup(fresh), cleanup(fresh)]).

% raises(:Goal, +Error): Goal raises an error that Error subsumes (not just any error, and
% not no error at all).
raises(Goal, Error) :-
    catch(Goal, E, true),
    assertion(nonvar(E)),
    assertion(subsumes_term(Error, E)).

test(unbound_map_from_base, [setup(fresh), throws(error(instantiation_error, _))]) :-
    hand_recognition(chair, 1.0, 0.0, 0.45, R),
    perceive(R, _).                          % was: taken as identity

test(unbound_element, [setup(fresh), throws(error(instantiation_error, _))]) :-
    hand_recognition(chair, 1.0, 0.0, 0.45, R),
    perceive(R, [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,_]).

test(element_not_a_number, [setup(fresh), throws(error(type_error(number, one), _))]) :-
    hand_recognition(chair, 1.0, 0.0, 0.45, R),
    perceive(R, [one,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]).

test(not_a_list, [setup(fresh), throws(error(type_error(list, pose(1)), _))]) :-
    hand_recognition(chair, 1.0, 0.0, 0.45, R),
    perceive(R, pose(1)).

test(scaling_is_not_rigid, [setup(fresh)]) :-
    hand_recognition(chair, 1.0, 0.0, 0.45, R),
    T = [2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1],
    raises(perceive(R, T),                   % was: taken, scaling every distance
           error(domain_error(rigid_transform, T), context(perceive/3, _))),
    assertion(\+ map_instance(_, _, _)).

test(nan_is_not_rigid, [setup(fresh)]) :-
    hand_recognition(chair, 1.0, 0.0, 0.45, R),
    NaN is nan,
    T = [NaN,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1],
    raises(perceive(R, T, []),      % was: a bare evaluation_error of is/2
           error(domain_error(rigid_transform, T), _)),
    assertion(\+ map_instance(_, _, _)).

test(infinite_or_huge_translation, [setup(fresh)]) :-
    hand_recognition(chair, 1.0, 0.0, 0.45, R),
    Inf is inf,
    T1 = [1,0,0,Inf, 0,1,0,0, 0,0,1,0, 0,0,0,1],
    raises(perceive(R, T1, []),
           error(domain_error(rigid_transform, T1), _)),
    T2 = [1,0,0,1.0e300, 0,1,0,0, 0,0,1,0, 0,0,0,1],
    raises(perceive(R, T2, []),
           error(domain_error(rigid_transform, T2), _)),
    assertion(\+ map_observation(_, _)).

test(reflection_and_last_row, [setup(fresh)]) :-
    hand_recognition(chair, 1.0, 0.0, 0.45, R),
    T1 = [-1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1],
    raises(perceive(R, T1, []),
           error(domain_error(rigid_transform, T1), _)),
    T2 = [1,0,0,0, 0,1,0,0, 0,0,1,0, 0.5,0,0,1],
    raises(perceive(R, T2, []),
           error(domain_error(rigid_transform, T2), _)).

test(a_rotation_within_tolerance_is_taken, [setup(fresh)]) :-
    hand_recognition(chair, 1.0, 0.0, 0.45, R),
    C is cos(0.3), S is sin(0.3), NS is -S,
    perceive(R, [C,NS,0,1.5, S,C,0,-2, 0,0,1,0, 0,0,0,1], []),
    assertion(map_instance(chair_1, chair, present)).

test(scene_transform_not_rigid, [setup(fresh)]) :-
    T = [1,0,0,0, 0,1,0,0, 0,0,3,0, 0,0,0,1],
    R = recognition(scene(T, given, [], []), []),
    raises(perceive(R, identity, []),
           error(domain_error(rigid_transform, T), context(perceive/3, _))),
    assertion(\+ map_observation(_, _)).

% A hand-written recognition whose numbers would fail in arithmetic (NaN, 1e200) or mean
% nothing (a negative area) is refused before anything is recorded; what was there stays.
test(unbounded_measurements_refused_before_recording, [setup(fresh)]) :-
    hand_recognition(chair, 1.0, 0.0, 0.45, R0),
    perceive(R0, identity, []),
    aggregate_all(count, map_observation(_, _), N0),
    NaN is nan,
    with_table_prop(position(_), position(point(NaN, 0.0, 0.74)), R1),
    raises(perceive(R1, identity, []), error(domain_error(position, _), context(perceive/3, _))),
    with_table_prop(position(_), position(point(1.0e200, 0.0, 0.74)), R2),
    raises(perceive(R2, identity, []), error(domain_error(position, 1.0e200), _)),
    with_table_prop(components([component(C, horizontal, CP)]),
                    components([component(C, horizontal, [area(-0.5)|CP1])]), R3),
    once(select(area(_), CP, CP1)),
    raises(perceive(R3, identity, []), error(domain_error(area, -0.5), _)),
    hand_recognition(table, 2.0, 0.0, 0.74, recognition(S5, [furniture(F5, table, _, P5)])),
    raises(perceive(recognition(S5, [furniture(F5, table, NaN, P5)]), identity, []),
           error(domain_error(score, _), _)),
    raises(perceive(recognition(S5, [furniture(F5, table, 0.9, P5)]), identity, [stamp(NaN)]),
           error(domain_error(stamp, _), _)),
    raises(perceive(recognition(S5, [furniture(F5, table, 0.9, P5)]), identity, [missing_after(5), remove_after(2)]),
           error(domain_error(remove_after, 2), _)),
    raises(perceive(recognition(S5, [furniture(F5, table, 0.9, P5)]), identity, [clutter_min(0.2), clutter_max(0.1)]),
           error(domain_error(clutter_max, 0.1), _)),
    aggregate_all(count, map_observation(_, _), N1),
    assertion(N1 == N0),
    assertion(map_instance(chair_1, chair, present)),
    assertion(\+ map_instance(_, table, _)).

% A malformed furniture or component term is an error naming it (perceive failed).
test(malformed_furniture_is_an_error, [setup(fresh)]) :-
    T = [1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,0.0,0.0,1.0],
    S = scene(T, identity, [], []),
    raises(perceive(recognition(S, [foo]), identity, []), error(type_error(furniture, foo), _)),
    raises(perceive(recognition(S, [furniture(f0, chair, 0.9, [position(point(1,0,0)), components(foo)])]), identity, []),
           error(type_error(list, foo), _)),
    C = component(h0, horizontal, [center(point(1,0,0.5))]),
    raises(perceive(recognition(S, [furniture(f0, chair, 0.9, [position(point(1,0,0)), components([C])])]), identity, []),
           error(domain_error(component, C), _)),
    assertion(\+ map_observation(_, _)).

% An option value left unbound is an instantiation error (view(_) was bound to auto, sync(_)
% to flush); perceive_cloud/3 takes no cloud(_) option (it was ignored).
test(unbound_option_values, [setup(fresh)]) :-
    hand_recognition(chair, 1.0, 0.0, 0.45, R),
    raises(perceive(R, identity, [view(_)]), error(instantiation_error, _)),
    tmp_kb_file('unbound_sync.db', F),
    raises(map_attach(F, [sync(_)]), error(instantiation_error, _)),
    raises(perceive_cloud(nocloud, identity, [cloud(foo)]),
           error(domain_error(perceive_cloud_option, cloud(foo)), _)),
    assertion(\+ map_observation(_, _)),
    assertion(\+ map_attached(_)).

% with_table_prop(?Old, +New, -Recognition): a hand-written table at (2, 0, 0.74) whose
% furniture property Old is replaced by New.
with_table_prop(Old, New, recognition(S, [furniture(F, table, Sc, [New|Props1])])) :-
    hand_recognition(table, 2.0, 0.0, 0.74, recognition(S, [furniture(F, table, Sc, Props)])),
    once(select(Old, Props, Props1)).

test(perceive_cloud_checks_the_pose_first, [setup(fresh)]) :-
    T = [2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1],
    raises(perceive_cloud(not_a_cloud, T, []),
           error(domain_error(rigid_transform, T), context(perceive_cloud/3, _))).

test(attach_a_device, [setup(fresh)]) :-
    raises(map_attach('/dev/zero'),          % was: out of memory, swipl aborted
           error(permission_error(open, source_sink, '/dev/zero'), context(map_attach/2, _))),
    assertion(\+ map_attached(_)).

test(attach_a_directory, [setup(fresh)]) :-
    tmp_kb_file('map_dir.db', D),
    (   exists_directory(D) -> true ; make_directory(D) ),
    catch(map_attach(D, [sync(close)]), E, true),
    delete_directory(D),
    assertion(nonvar(E)),
    assertion(subsumes_term(error(permission_error(open, source_sink, D),
                                  context(map_attach/2, _)), E)).

test(a_refused_file_keeps_the_attached_map, [setup(fresh)]) :-
    tmp_kb_file('kept.db', F),
    (   exists_file(F) -> delete_file(F) ; true ),
    map_attach(F),
    hand_recognition(chair, 1.0, 0.0, 0.45, R), perceive(R, identity, []),
    catch(map_attach('/dev/zero'), error(permission_error(_, _, _), _), true),
    assertion(map_attached(F)),
    assertion(map_instance(chair_1, chair, present)),
    map_detach.

% A file that is no journal (here a point cloud's header and a text) is neither attached nor
% changed (it was truncated and moved to File.partial), and the map attached before stays; so
% with a path whose directory does not exist (it detached the map). A snapshot does not
% replace such a file either.
test(a_file_that_is_no_journal_is_left_alone, [setup(fresh)]) :-
    tmp_kb_file('kept2.db', F),
    (   exists_file(F) -> delete_file(F) ; true ),
    map_attach(F),
    hand_recognition(chair, 1.0, 0.0, 0.45, R), perceive(R, identity, []),
    tmp_kb_file('not_a_journal.pcd', P),
    Text = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n",
    setup_call_cleanup(open(P, write, Out), write(Out, Text), close(Out)),
    catch(map_attach(P), E1, true),
    assertion(subsumes_term(error(domain_error(map_file, P), context(map_attach/2, _)), E1)),
    read_file_to_string(P, After, []),
    assertion(After == Text),
    atom_concat(P, '.partial', Partial),
    assertion(\+ exists_file(Partial)),
    catch(map_snapshot(P), E2, true),
    assertion(subsumes_term(error(domain_error(map_file, P), context(map_snapshot/1, _)), E2)),
    read_file_to_string(P, After2, []),
    assertion(After2 == Text),
    tmp_kb_file('events.db', U),             % a journal term that is no map event
    setup_call_cleanup(open(U, write, Out2),
                       format(Out2, "created(1.0).~nassert(event(a,b,c)).~n", []), close(Out2)),
    catch(map_attach(U), E3, true),
    assertion(subsumes_term(error(domain_error(map_file, U), _), E3)),
    catch(map_attach('/nonexistent_dir/x.db'), E4, true),
    assertion(subsumes_term(error(existence_error(directory, '/nonexistent_dir'), context(map_attach/2, _)), E4)),
    assertion(map_attached(F)),
    assertion(map_instance(chair_1, chair, present)),
    map_detach,
    delete_file(P), delete_file(U).

% Not onto a device: without the check the snapshot would replace it (as root, /dev/null).
test(snapshot_onto_a_directory, [setup(fresh)]) :-
    tmp_kb_file('snap_dir.db', D),
    (   exists_directory(D) -> true ; make_directory(D) ),
    catch(map_snapshot(D), E, true),
    delete_directory(D),
    assertion(nonvar(E)),
    assertion(subsumes_term(error(permission_error(open, source_sink, D),
                                  context(map_snapshot/1, _)), E)).

% with_pca_vectors(+T0, +PV, -T): T0 with every pca_vectors(_) replaced by pca_vectors(PV).
with_pca_vectors(pca_vectors(_), PV, pca_vectors(PV)) :- !.
with_pca_vectors(T0, PV, T) :-
    compound(T0), !,
    T0 =.. [N|As0], maplist(with_pca_vectors_arg(PV), As0, As), T =.. [N|As].
with_pca_vectors(T, _, T).

with_pca_vectors_arg(PV, A0, A) :- with_pca_vectors(A0, PV, A).

% A plane normal that is no unit vector is the recognition's error, named by perceive/3 (it was
% a domain_error(plane) of domus_surface_occupancy/5); a vertical "normal" only goes without
% an occupancy grid (no surface to put things on).
test(plane_normal_checked, [setup(fresh)]) :-
    chair_recognition(2.0, 0.0, _, Cloud),
    hand_recognition(chair, 2.0, 0.0, 0.45, R0),
    with_pca_vectors(R0, [[1.0,0.0,0.0],[0.0,1.0,0.0],[0.0,0.0,0.0]], R1),
    raises(perceive(R1, identity, [cloud(Cloud)]),
           error(domain_error(pca_vectors, [0.0,0.0,0.0]), context(perceive/3, _))),
    assertion(\+ map_instance(_, _, _)),
    with_pca_vectors(R0, [[0.0,1.0,0.0],[0.0,0.0,1.0],[1.0,0.0,0.0]], R2),
    perceive(R2, identity, [cloud(Cloud)]),
    findall(P, map_surface(_, _, P), [Props]),
    assertion(\+ memberchk(occupancy(_), Props)),
    memberchk(tilt_deg(T), Props),
    assertion(abs(T - 90) < 1e-6).

:- end_tests(map_bad_input).
