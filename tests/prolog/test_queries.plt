/*  Tests of the robot's queries (prolog/domus_queries.pl) on scenes extracted by the real
    pipeline: synthetic base-frame scenes (a table cluttered with cups, a bed and a table), the
    real office frame data/pcl/office1.pcd and, when /work/shared is there, the real labelled
    table-top frame learn40.pcd.

    Run:  DOMUS_LIB_DIR=build/lib scripts/run-plunit tests/prolog/test_queries.plt
*/
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(process)).
:- use_module(library(http/json)).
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
:- use_module(library(domus_queries)).
:- use_module(library(domus_models)).
:- use_module(test_kb_support).

fresh :-
    map_detach,
    map_clear,
    kb_reset_settings.

floor_part(floor(0.0, -2.0, 4.0, 2.0)).

table_parts(X0, Y0, X1, Y1, Z,
            [ box_top(X0, Y0, X1, Y1, Z),
              cylinder(A0, B0, 0.025, 0.0, Zl), cylinder(A1, B0, 0.025, 0.0, Zl),
              cylinder(A0, B1, 0.025, 0.0, Zl), cylinder(A1, B1, 0.025, 0.0, Zl) ]) :-
    A0 is X0 + 0.05, A1 is X1 - 0.05, B0 is Y0 + 0.05, B1 is Y1 - 0.05, Zl is Z - 0.01.

cup_part(Z, cup(X, Y, R, H), cylinder(X, Y, R, Z1, Z2)) :-
    Z1 is Z + 0.005, Z2 is Z + H.

% perceive_parts(+Parts, +Labels): extract the scene, recognise (by hand) the horizontal
% planes at the given heights as the given classes, perceive with the cloud.
perceive_parts(Parts, Labels) :-
    scene_from_parts(Parts, Cloud, Scene, 0.01),
    foldl(label_furniture(Scene), Labels, Fs, 0, _),
    recognition_of(Scene, Fs, Rec),
    perceive(Rec, identity, [cloud(Cloud)]).

label_furniture(Scene, Class-H, F, K0, K) :-
    K is K0 + 1,
    format(atom(Id), 'f~d', [K0]),
    horizontal_at(Scene, H, C),
    furniture_term(Id, Class, C, F).

:- begin_tests(cluttered_table, [setup(fresh), cleanup(fresh)]).

cups([cup(1.7, -0.2, 0.04, 0.10), cup(2.0, 0.15, 0.04, 0.12), cup(2.3, -0.1, 0.035, 0.09),
      cup(1.9, -0.05, 0.04, 0.10), cup(2.2, 0.25, 0.045, 0.11)]).

test(no_place_on_or_beside_a_cup, [setup(fresh)]) :-
    floor_part(Fl),
    table_parts(1.5, -0.4, 2.5, 0.4, 0.75, T),
    cups(Cups),
    maplist(cup_part(0.75), Cups, CupParts),
    append([[Fl], T, CupParts], Parts),
    perceive_parts(Parts, [dining_table-0.75]),
    findall(S-P, place_for(glass, S, P), Answers),
    assertion(Answers = [dining_table_1-_]),
    forall(member(_-point(X, Y, Z), Answers),
           ( assertion(abs(Z - 0.75) < 0.01),
             assertion(X > 1.5 + 0.04), assertion(X < 2.5 - 0.04),
             assertion(Y > -0.4 + 0.04), assertion(Y < 0.4 - 0.04),
             forall(member(cup(CX, CY, CR, _), Cups),
                    ( D is sqrt((X-CX)**2 + (Y-CY)**2),
                      % glass radius 0.04 + clutter margin 0.03, less one 2 cm cell
                      assertion(D >= CR + 0.04 + 0.03 - 0.02) )) )),
    findall(Th, stands_on(dining_table_1, Th), Things),
    length(Things, NT),
    assertion(NT == 5),
    assertion(\+ free_surface(dining_table_1, _)).

test(a_full_table_has_no_place, [setup(fresh)]) :-
    floor_part(Fl),
    table_parts(1.5, -0.3, 2.1, 0.3, 0.75, T),
    findall(cup(X, Y, 0.04, 0.1),
            ( between(0, 4, I), between(0, 4, J),
              X is 1.56 + I * 0.12, Y is -0.24 + J * 0.12 ), Cups),
    maplist(cup_part(0.75), Cups, CupParts),
    append([[Fl], T, CupParts], Parts),
    perceive_parts(Parts, [dining_table-0.75]),
    assertion(supporting_surface(dining_table_1)),
    assertion(\+ place_for(glass, _, _)),
    assertion(\+ place_for(cup, _, _)).

test(an_empty_table_is_free_and_takes_a_laptop, [setup(fresh)]) :-
    floor_part(Fl),
    table_parts(1.5, -0.4, 2.5, 0.4, 0.75, T),
    perceive_parts([Fl|T], [dining_table-0.75]),
    free_surface(dining_table_1, A),
    assertion(abs(A - 0.8) < 0.1),
    assertion(place_for(laptop, dining_table_1, _)),
    assertion(place_for(plate, dining_table_1, _)),
    catch(place_for(piano, _, _), E, true),
    assertion(E = error(existence_error(object_footprint, piano), context(place_for/4, _))),
    catch(place_for(glass, _, _, [max_tilt_deg(200)]), E2, true),
    assertion(E2 = error(domain_error(max_tilt_deg, 200), context(place_for/4, _))),   % the caller, not kb_check_setting/2
    catch(place_for(glass, _, _, [reach(-1, 0.5)]), E2b, true),
    assertion(E2b = error(domain_error(reach_min, -1), context(place_for/4, _))),
    catch(place_for(glass, _, _, [reach(0.3, high)]), E3, true),
    assertion(E3 = error(type_error(number, high), _)),
    catch(place_for(glass, _, _, [_]), E4, true),
    assertion(E4 = error(instantiation_error, context(place_for/4, _))),
    % must_be/2's errors carry no context: the query's own is given, so messages name it
    forall(member(G-PI, [place_for(42, _, _)-place_for/4, place_for(glass, _, _, foo)-place_for/4,
                         supporting_surface(_, foo)-supporting_surface/2, can_sit(42, _, _)-can_sit/3,
                         furniture_near(point(a, 0, 0), 1, _, _)-furniture_near/4,
                         furniture_in_region(polygon(foo), _)-furniture_in_region/2]),
           ( catch(G, error(_, C), true), assertion(C = context(PI, _)) )).

:- end_tests(cluttered_table).

% place_for/3 keeps its ranking and each surface's free spot between questions (caches keyed
% by the map's generation, the surface's grid and the robot's position): every change of the
% map must show in the next answer.
:- begin_tests(place_cache, [setup(fresh), cleanup(fresh)]).

% the table of cluttered_table seen from the origin, with Cups on it
perceive_table(Cups, Options) :-
    floor_part(Fl),
    table_parts(1.5, -0.4, 2.5, 0.4, 0.75, T),
    maplist(cup_part(0.75), Cups, CupParts),
    append([[Fl], T, CupParts], Parts),
    scene_from_parts(Parts, Cloud, Scene, 0.01),
    horizontal_at(Scene, 0.75, C),
    furniture_term(f0, dining_table, C, F),
    recognition_of(Scene, [F], Rec),
    perceive(Rec, identity, [cloud(Cloud), view(none)|Options]).

full_table_cups(Cups) :-
    findall(cup(X, Y, 0.04, 0.1),
            ( between(0, 8, I), between(0, 6, J),
              X is 1.56 + I * 0.11, Y is -0.34 + J * 0.11 ), Cups).

xy_dist(point(X0, Y0, _), point(X1, Y1, _), D) :-
    D is sqrt((X0-X1)**2 + (Y0-Y1)**2).

test(a_cached_answer_follows_the_map, [setup(fresh)]) :-
    perceive_table([], []),
    findall(S-P, place_for(glass, S, P), [dining_table_1-P1]),
    findall(S-P, place_for(glass, S, P), A1b),
    assertion(A1b == [dining_table_1-P1]),              % asked again: the same answer
    % clutter appears where the glass would go, seen from the same pose: the spot moves off it
    P1 = point(X1, Y1, _),
    perceive_table([cup(X1, Y1, 0.04, 0.10)], []),
    findall(S-P, place_for(glass, S, P), [dining_table_1-P2]),
    xy_dist(P1, P2, D12),
    assertion(D12 >= 0.04 + 0.04 + 0.03 - 0.02),
    % explain/2 measures the same spot as the ranking
    once(explain(place_for(glass, dining_table_1, P2), W)),
    assertion(memberchk(measured(clutter_clearance(_), _), W)),
    tmp_kb_file('place_cache.db', Snap),
    map_snapshot(Snap),
    % the table filled up: it drops out
    full_table_cups(Full),
    perceive_table(Full, []),
    assertion(supporting_surface(dining_table_1)),
    assertion(\+ place_for(glass, _, _)),
    % map_clear/0: nothing; the empty table again: the first spot again
    map_clear,
    assertion(\+ place_for(glass, _, _)),
    perceive_table([], []),
    findall(S-P, place_for(glass, S, P), A4),
    assertion(A4 == [dining_table_1-P1]),
    % map_attach/1 of the journal with the cup on the table: the spot beside the cup
    map_attach(Snap),
    findall(S-P, place_for(glass, S, P), A5),
    assertion(A5 == [dining_table_1-P2]),
    map_detach,
    assertion(\+ place_for(glass, _, _)),
    delete_file(Snap).

test(a_removed_instance_is_no_place, [setup(fresh)]) :-
    perceive_table([], []),
    assertion(place_for(glass, dining_table_1, _)),
    % not seen where it was expected (view(all)): missing, then removed
    perceive(recognition(scene([1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,0.0,0.0,1.0],
                               identity, [], []), []),
             identity, [view(all), missing_after(1), remove_after(1)]),
    assertion(\+ map_instance(dining_table_1, _, _)),
    assertion(\+ place_for(glass, _, _)).

test(the_robot_moving_moves_the_nearness, [setup(fresh)]) :-
    perceive_table([], []),
    once(explain(place_for(glass, dining_table_1, _), W1)),
    memberchk(measured(distance_to_robot(D1)), W1),
    % an empty observation from 3 m further away along x (view(none): nothing missed)
    perceive(recognition(scene([1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,0.0,0.0,1.0],
                               identity, [], []), []),
             [1,0,0,-3.0, 0,1,0,0, 0,0,1,0, 0,0,0,1], [view(none)]),
    once(explain(place_for(glass, dining_table_1, _), W2)),
    memberchk(measured(distance_to_robot(D2)), W2),
    assertion(abs(D2 - (D1 + 3.0)) < 0.05).

% the table of perceive_table/2 seen from the robot pose (DX, DY): a second instance in the map
% when that is beyond the matching gate
perceive_table_from(DX, DY, Cups) :-
    floor_part(Fl),
    table_parts(1.5, -0.4, 2.5, 0.4, 0.75, T),
    maplist(cup_part(0.75), Cups, CupParts),
    append([[Fl], T, CupParts], Parts),
    scene_from_parts(Parts, Cloud, Scene, 0.01),
    horizontal_at(Scene, 0.75, C),
    furniture_term(f0, dining_table, C, F),
    recognition_of(Scene, [F], Rec),
    perceive(Rec, [1,0,0,DX, 0,1,0,DY, 0,0,1,0, 0,0,0,1], [cloud(Cloud), view(none)]).

% place_for's answers from the kept place index, and from one built anew
answers_kept_and_anew(Kept, Anew) :-
    findall(S-P, place_for(glass, S, P), Kept),
    retractall(domus_queries:place_index(_, _, _, _, _)),
    findall(S-P, place_for(glass, S, P), Anew).

% the ranking's scores (C++) and explain's (Prolog) for the same answers
ranked_and_explained_scores(Ranked, Explained) :-
    domus_queries:object_radius(glass, R),
    domus_queries:query_options([], Q),
    domus_queries:ranked_places(R, Q, L),
    pairs_keys(L, Ranked),
    findall(Sc, ( member(_-(S-P), L),
                  once(explain(place_for(glass, S, P), W)),
                  memberchk(derived(score(Sc), _), W) ), Explained).

test(the_kept_index_ranks_as_one_built_anew, [setup(fresh)]) :-
    perceive_table_from(0.0, 0.0, []),
    perceive_table_from(0.0, 3.0, []),                % robot at (0, 3): the second table nearer
    answers_kept_and_anew(A1, A1n),
    assertion(A1 == A1n),
    assertion(pairs_keys(A1, [dining_table_2, dining_table_1])),
    ranked_and_explained_scores(R1, E1),
    assertion(R1 == E1),                              % the same score, to the last bit
    assertion(msort(R1, [_, _])), R1 = [S11, S12], assertion(S11 > S12),
    % a cup on the second table's spot (incremental: only dining_table_2 is put again)
    A1 = [_-point(X2, Y2, _)|_],
    LX is X2, LY is Y2 - 3.0,
    perceive_table_from(0.0, 3.0, [cup(LX, LY, 0.04, 0.10)]),
    answers_kept_and_anew(A2, A2n),
    assertion(A2 == A2n),
    memberchk(dining_table_2-Q2, A2),
    xy_dist(point(X2, Y2, 0), Q2, D2),
    assertion(D2 >= 0.09),
    % the robot moves to (0, -3): the first table is nearer; no surface changed
    perceive(recognition(scene([1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,0.0,0.0,1.0],
                               identity, [], []), []),
             [1,0,0,0.0, 0,1,0,-3.0, 0,0,1,0, 0,0,0,1], [view(none)]),
    answers_kept_and_anew(A3, A3n),
    assertion(A3 == A3n),
    assertion(pairs_keys(A3, [dining_table_1, dining_table_2])),
    ranked_and_explained_scores(R3, E3),
    assertion(R3 == E3).

:- end_tests(place_cache).

:- begin_tests(bed_and_table, [setup(fresh), cleanup(fresh)]).

bed_table_scene :-
    floor_part(Fl),
    table_parts(1.5, -1.2, 2.3, -0.4, 0.75, T),
    Bed = [ bumpy_top(1.0, 0.2, 3.0, 1.6, 0.5, 0.03), wall_x(0.98, 0.2, 1.6, 0.0, 0.49) ],
    append([[Fl], T, Bed], Parts),
    perceive_parts(Parts, [dining_table-0.75, bed-0.5]).

test(glass_on_the_table_person_on_the_bed, [setup((fresh, bed_table_scene))]) :-
    findall(S, place_for(glass, S, _), Ss),
    assertion(Ss == [dining_table_1]),
    findall(F, can_lie(person, F, _), Ls),
    assertion(Ls == [bed_1]),
    findall(F, can_sit(person, F, _), Sits),
    assertion(Sits == [bed_1]),
    % two facts for one agent and posture: each piece is still answered once
    setup_call_cleanup(
        assertz(domus_queries:agent_posture(person, sitting, [heights(0.35, 0.70), min_area(0.04)]), Ref),
        findall(F, can_sit(person, F, _), Sits2),
        erase(Ref)),
    assertion(Sits2 == [bed_1]),
    assertion(\+ supporting_surface(bed_1)),
    explain(place_for(glass, dining_table_1, _), Why),
    assertion(memberchk(ontology(affords(dining_table, supporting, role(top))), Why)),
    assertion(memberchk(measured(tilt_deg(_), at_most(10.0)), Why)),
    explain(can_lie(person, bed_1, _), WhyBed),
    assertion(memberchk(ontology(affords(bed, lying, role(mattress))), WhyBed)).

% An L-shaped seat: the centre of its points, (2.05, 0.15), lies in the corner's empty square,
% off the seat.  The sitting point is on the seat, its cell deepest in the seen surface.
test(an_l_shaped_seat_is_sat_on_not_beside, [setup(fresh)]) :-
    floor_part(Fl),
    perceive_parts([Fl, box_top(1.8, -0.2, 2.6, 0.0, 0.45), box_top(1.8, 0.0, 2.0, 0.8, 0.45)],
                   [couch-0.45]),
    map_surface(couch_1, couch_1, Props),
    memberchk(center(point(CX, CY, _)), Props),
    assertion((CX > 2.0, CY > 0.0)),            % the centre: off the seat
    findall(P, can_sit(person, couch_1, P), [point(X, Y, Z)]),
    assertion(((X =< 2.0, Y >= -0.2, Y =< 0.8) ; (Y =< 0.0, X >= 1.8, X =< 2.6))),
    assertion(X >= 1.8),
    assertion(abs(Z - 0.45) < 0.01),
    explain(can_sit(person, couch_1, _), Why),
    memberchk(measured(seen_surface_clearance(C), deepest_free_cell), Why),
    assertion((C > 0.05, C =< 0.15)).           % arms 0.2 m wide: at most their corner's half-diagonal

test(an_unrecognised_bumpy_surface_is_not_flat, [setup(fresh)]) :-
    floor_part(Fl),
    perceive_parts([Fl, bumpy_top(1.0, -0.7, 3.0, 0.7, 0.5, 0.05)], [unknown-0.5]),
    surface_flatness(unknown_1, FD),
    assertion(FD > 0.012),
    assertion(\+ supporting_surface(unknown_1, [unrecognised(true)])),
    % the same surface with a laxer flatness threshold is accepted (when unrecognised
    % furniture is asked for at all)
    assertion(supporting_surface(unknown_1, [max_flat_dev(0.05), unrecognised(true)])),
    assertion(\+ supporting_surface(unknown_1, [max_flat_dev(0.05)])).

:- end_tests(bed_and_table).

:- begin_tests(what_supports, [setup(fresh), cleanup(fresh)]).

% A table at 0.75 m, a chair whose seat (0.45 m, flat, rigid, in reach, free) passes every
% geometric test, and an unrecognised flat board at 0.60 m: only the table is offered for a
% glass; the board only when unrecognised furniture is asked for; the chair is for sitting.
table_chair_board :-
    floor_part(Fl),
    table_parts(1.5, -1.2, 2.3, -0.4, 0.75, T),
    Chair = [ box_top(1.6, 0.2, 2.0, 0.6, 0.45), cylinder(1.65, 0.25, 0.015, 0.0, 0.44),
              cylinder(1.95, 0.55, 0.015, 0.0, 0.44), wall_x(2.02, 0.2, 0.6, 0.46, 0.9) ],
    Board = [ box_top(2.6, 0.0, 3.2, 0.5, 0.60), cylinder(2.9, 0.25, 0.03, 0.0, 0.59) ],
    append([[Fl], T, Chair, Board], Parts),
    perceive_parts(Parts, [dining_table-0.75, chair-0.45, unknown-0.60]).

test(glass_only_on_the_table, [setup((fresh, table_chair_board))]) :-
    findall(S, place_for(glass, S, _), Ss),
    assertion(Ss == [dining_table_1]),
    findall(S, supporting_surface(S), Sup),
    assertion(Sup == [dining_table_1]),
    % the chair's seat is a seat: a person and the robot can sit there
    findall(F, can_sit(person, F, _), Sits),
    assertion(Sits == [chair_1]),
    % its seat is flat and in reach: it is the ontology that rules it out
    surface_flatness(chair_1, FD),
    assertion(FD =< 0.012),
    assertion(\+ kb_class_affords(chair, supporting)),
    assertion(\+ supporting_surface(chair_1, [unrecognised(true)])).

test(unrecognised_furniture_only_on_request, [setup((fresh, table_chair_board))]) :-
    findall(S, place_for(glass, S, _, [unrecognised(true)]), Ss),
    assertion(msort(Ss, [dining_table_1, unknown_1])),
    explain(place_for(glass, unknown_1, _, [unrecognised(true)]), Why),
    assertion(memberchk(ontology(no_main_part_stated(unknown)), Why)),
    % the setting does the same for every query
    setup_call_cleanup(kb_set_setting(unrecognised, true),
                       findall(S, supporting_surface(S), Sup),
                       kb_reset_settings),
    assertion(msort(Sup, [dining_table_1, unknown_1])),
    catch(place_for(glass, _, _, [unrecognised(yes)]), E, true),
    assertion(E = error(type_error(boolean, yes), _)),
    catch(kb_set_setting(unrecognised, 1), E2, true),
    assertion(E2 = error(type_error(boolean, 1), _)).

% Ranking: two equal tables, the robot at the origin (identity pose): the nearer one first;
% cups over most of the nearer one: the free one first. Scores descend in answer order.
ranked(Answers) :-
    findall(S-Sc, ( place_for(glass, S, _),
                    explain(place_for(glass, S, _), W),
                    memberchk(derived(score(Sc), _), W) ), Answers).

test(ranked_best_first, [setup(fresh)]) :-
    table_parts(1.5, -0.4, 2.3, 0.4, 0.75, Near),
    table_parts(3.4, -0.4, 4.2, 0.4, 0.75, Far),
    scene_from_parts([floor(0.0, -2.0, 5.0, 2.0)|Near] , C1, S1, 0.01),
    scene_from_parts([floor(0.0, -2.0, 5.0, 2.0)|Far], C2, S2, 0.01),
    % the two tables seen one after the other from the same pose (view(none): not missed)
    horizontal_at(S1, 0.75, T1), furniture_term(f0, dining_table, T1, F1),
    perceive(recognition(S1, [F1]), identity, [cloud(C1), view(none)]),
    horizontal_at(S2, 0.75, T2), furniture_term(f0, dining_table, T2, F2),
    perceive(recognition(S2, [F2]), identity, [cloud(C2), view(none)]),
    ranked(A1),
    assertion(A1 = [dining_table_1-_, dining_table_2-_]),
    pairs_values(A1, [Sc1, Sc2]),
    assertion(Sc1 > Sc2),
    % cups over most of the near table: less free area, the far table first
    findall(cup(X, Y, 0.04, 0.1),
            ( between(0, 3, I), between(0, 4, J),
              X is 1.58 + I * 0.12, Y is -0.32 + J * 0.16 ), Cups),
    maplist(cup_part(0.75), Cups, CupParts),
    append([[floor(0.0, -2.0, 5.0, 2.0)], Near, CupParts], Parts3),
    scene_from_parts(Parts3, C3, S3, 0.01),
    horizontal_at(S3, 0.75, T3), furniture_term(f0, dining_table, T3, F3),
    perceive(recognition(S3, [F3]), identity, [cloud(C3), view(none)]),
    map_updates(3, U3), assertion(memberchk(updated(dining_table_1, _), U3)),
    ranked(A2),
    assertion(A2 = [dining_table_2-_, dining_table_1-_]),   % the cluttered table still has room
    pairs_values(A2, Ss2),
    msort(Ss2, Sorted), reverse(Sorted, Desc),
    assertion(Desc == Ss2).

:- end_tests(what_supports).

:- begin_tests(ontology_driven, [setup(fresh), cleanup(fresh)]).

% A class that exists only in this test: declared in a Turtle file, used by every query.
test(new_class_works_without_touching_rules, [setup(fresh)]) :-
    floor_part(Fl),
    Stool = [box_top(1.8, -0.2, 2.2, 0.2, 0.45), cylinder(2.0, 0.0, 0.03, 0.0, 0.44)],
    perceive_parts([Fl|Stool], [kb_test_stool-0.45]),
    assertion(\+ can_sit(person, _, _)),             % not in the ontology yet
    tmp_kb_file('kb_test_stool.ttl', F),
    setup_call_cleanup(open(F, write, Out),
        format(Out, "@prefix domus: <http://domus-project.org/ontology/domus#> .~n\c
                     @prefix owl: <http://www.w3.org/2002/07/owl#> .~n\c
                     @prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .~n\c
                     domus:kb_test_stool a owl:Class ; rdfs:subClassOf domus:seating ;~n\c
                     rdfs:subClassOf [ a owl:Restriction ; owl:onProperty domus:mainPart ;~n\c
                                       owl:someValuesFrom domus:seat_part ] .~n", []),
        close(Out)),
    kb_load_ontology(F),
    assertion(kb_is_a(kb_test_stool, seating)),
    findall(S, can_sit(person, S, _), Ss),
    assertion(Ss == [kb_test_stool_1]),
    assertion(\+ can_lie(person, _, _)),
    map_surface(kb_test_stool_1, _, Props),
    assertion(memberchk(role(seat_part), Props)).

% Two classes that exist only in this test, each added as a model file (models/ format) and a
% Turtle file: a stool (seating, main part a seat) and a side table (a table: it inherits the
% main part `top` and with it the supporting affordance). The real recogniser names them, and
% every query treats them by what the ontology says they are; no rule names them.
test(new_class_in_models_and_ontology_in_every_query,
     [ setup(fresh),
       cleanup(forall(member(M, [kb_test_bench, kb_test_side_table]),
                      catch(domus_unload_model(M), _, true))) ]) :-
    write_test_file('kb_test_bench.pl',
        "model(kb_test_bench, [kind(category), description(\"bench: a seat 0.40-0.50 m high on legs, no backrest\")]).~n\c
         main(kb_test_bench, seat).~n\c
         vertex(kb_test_bench, seat, horizontal, seat, [height(0.45, 0.05), height_dev(0.008, 0.008), area(0.12, 0.08)], [faces(up)]).~n\c
         vertex(kb_test_bench, leg1, leg, leg, [height(0.26, 0.08), height_dev(0.09, 0.04), area(0.02, 0.02)], [relation(under)]).~n\c
         vertex(kb_test_bench, leg2, leg, leg, [height(0.26, 0.08), height_dev(0.09, 0.04), area(0.02, 0.02)], [relation(under)]).~n\c
         vertex(kb_test_bench, leg3, leg, leg, [height(0.26, 0.08), height_dev(0.09, 0.04), area(0.02, 0.02)], [relation(under)]).~n\c
         edge(kb_test_bench, seat, leg1).~nedge(kb_test_bench, seat, leg2).~nedge(kb_test_bench, seat, leg3).~n",
        BenchModel),
    write_test_file('kb_test_side_table.pl',
        "model(kb_test_side_table, [kind(category), description(\"side table: a small top 0.56-0.64 m high on three legs\")]).~n\c
         main(kb_test_side_table, top).~n\c
         vertex(kb_test_side_table, top, horizontal, top, [height(0.60, 0.04), height_dev(0.006, 0.006), area(0.20, 0.08)], [faces(up)]).~n\c
         vertex(kb_test_side_table, leg1, leg, leg, [height(0.33, 0.08), height_dev(0.13, 0.04), area(0.03, 0.02)], [relation(under)]).~n\c
         vertex(kb_test_side_table, leg2, leg, leg, [height(0.33, 0.08), height_dev(0.13, 0.04), area(0.03, 0.02)], [relation(under)]).~n\c
         vertex(kb_test_side_table, leg3, leg, leg, [height(0.33, 0.08), height_dev(0.13, 0.04), area(0.03, 0.02)], [relation(under)]).~n\c
         edge(kb_test_side_table, top, leg1).~nedge(kb_test_side_table, top, leg2).~nedge(kb_test_side_table, top, leg3).~n",
        SideModel),
    domus_load_model_file(BenchModel),
    domus_load_model_file(SideModel),
    floor_part(Fl),
    Parts = [ Fl,
              box_top(1.8, -0.2, 2.2, 0.2, 0.45),                       % the bench
              cylinder(1.85, -0.15, 0.015, 0.0, 0.44), cylinder(2.15, -0.15, 0.015, 0.0, 0.44),
              cylinder(1.85, 0.15, 0.015, 0.0, 0.44), cylinder(2.15, 0.15, 0.015, 0.0, 0.44),
              box_top(1.8, 0.8, 2.3, 1.2, 0.60),                        % the side table
              cylinder(1.9, 0.9, 0.02, 0.0, 0.59), cylinder(2.2, 0.9, 0.02, 0.0, 0.59),
              cylinder(2.05, 1.1, 0.02, 0.0, 0.59) ],
    scene_from_parts(Parts, Cloud, Scene, 0.01),
    scene_recognition(Scene, Rec, []),
    perceive(Rec, identity, [cloud(Cloud)]),
    findall(I-C, map_instance(I, C, present), Is0),
    msort(Is0, Is),
    assertion(Is == [kb_test_bench_1-kb_test_bench, kb_test_side_table_1-kb_test_side_table]),
    % recognised, but the ontology does not know them yet: nothing is offered
    assertion(\+ can_sit(person, _, _)),
    assertion(\+ place_for(glass, _, _)),
    write_test_file('kb_test_classes.ttl',
        "@prefix domus: <http://domus-project.org/ontology/domus#> .~n\c
         @prefix owl: <http://www.w3.org/2002/07/owl#> .~n\c
         @prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .~n\c
         domus:kb_test_bench a owl:Class ; rdfs:subClassOf domus:seating ;~n\c
             rdfs:subClassOf [ a owl:Restriction ; owl:onProperty domus:mainPart ;~n\c
                               owl:someValuesFrom domus:seat_part ] .~n\c
         domus:kb_test_side_table a owl:Class ; rdfs:subClassOf domus:table .~n",
        TTL),
    kb_load_ontology(TTL),
    % sitting: the bench (a person and the robot), not the side table
    findall(F, can_sit(person, F, _), Sits),
    assertion(Sits == [kb_test_bench_1]),
    findall(F, can_sit(robot, F, _), RSits),
    assertion(RSits == [kb_test_bench_1]),
    assertion(\+ can_lie(person, _, _)),
    % putting down: the side table (its top), not the bench's seat
    findall(S-P, place_for(glass, S, P), [kb_test_side_table_1-point(X, Y, Z)]),
    assertion(abs(Z - 0.60) < 0.01),
    assertion((X > 1.8, X < 2.3, Y > 0.8, Y < 1.2)),
    findall(S, supporting_surface(S), Sup),
    assertion(Sup == [kb_test_side_table_1]),
    assertion(free_surface(kb_test_side_table_1, _)),
    assertion(\+ stands_on(kb_test_side_table_1, _)),
    findall(I, furniture_near(point(2.0, 0.5, 0.0), 0.8, I, _), Near),
    assertion(msort(Near, [kb_test_bench_1, kb_test_side_table_1])),
    assertion(furniture_in_region(box(1.7, 0.7, 2.4, 1.3), kb_test_side_table_1)),
    explain(place_for(glass, kb_test_side_table_1, _), Why),
    assertion(memberchk(ontology(affords(kb_test_side_table, supporting, role(top))), Why)),
    explain(can_sit(person, kb_test_bench_1, _), WhySit),
    assertion(memberchk(ontology(affords(kb_test_bench, sitting, role(seat_part))), WhySit)).

write_test_file(Name, Format, Path) :-
    tmp_kb_file(Name, Path),
    setup_call_cleanup(open(Path, write, Out), format(Out, Format, []), close(Out)).

:- end_tests(ontology_driven).

:- begin_tests(office_frame, [setup(fresh), cleanup(fresh)]).

% One more observation of the office frame's scene with the robot turned by 90 degrees.
hand_recognition_quarter_turn :-
    map_last_observation(N),
    map_observation(N, _),
    kb_test_root(Root),
    atomic_list_concat([Root, 'data/pcl/office1.pcd'], /, P),
    domus_load_cloud(P, C),
    domus_scene(C, Scene, []),
    perceive(recognition(Scene, []), [0.0,-1.0,0.0,5.0, 1.0,0.0,0.0,2.0, 0.0,0.0,1.0,0.0, 0.0,0.0,0.0,1.0], [view(none)]).

office_session :-
    kb_test_root(Root),
    atomic_list_concat([Root, 'data/pcl/office1.pcd'], /, P),
    domus_load_cloud(P, C),
    domus_scene(C, Scene, []),
    horizontal_at(Scene, 0.81, Desk),
    horizontal_at(Scene, 0.50, Seat),
    furniture_term(f0, dining_table, Desk, F0),
    furniture_term(f1, chair, Seat, F1),
    perceive(recognition(Scene, [F0, F1]), identity, [cloud(C)]).

test(glass_on_the_desk_person_on_the_chair, [setup((fresh, office_session))]) :-
    findall(S-P, place_for(glass, S, P), [dining_table_1-point(X, Y, Z)|_]),
    map_surface(dining_table_1, _, Props),
    memberchk(polygon(Poly), Props),
    assertion(abs(Z - 0.81) < 0.03),
    assertion(furniture_in_region(polygon(Poly), dining_table_1)),
    assertion(inside(Poly, X, Y)),
    findall(F, can_sit(person, F, _), Sits),
    assertion(Sits == [chair_1]),
    findall(I, furniture_near(point(X, Y, Z), 0.5, I, _), Near),
    assertion(memberchk(dining_table_1, Near)).

% inside(+Polygon, +X, +Y): crossing-number test, written here independently of the library.
inside(Poly, X, Y) :-
    last(Poly, L),
    edges([L|Poly], X, Y, 0, C),
    C mod 2 =:= 1.

edges([_], _, _, C, C) :- !.
edges([AX-AY, BX-BY|T], X, Y, C0, C) :-
    (   ( AY > Y, BY =< Y ; AY =< Y, BY > Y ),
        X < AX + (Y - AY) * (BX - AX) / (BY - AY)
    ->  C1 is C0 + 1
    ;   C1 = C0
    ),
    edges([BX-BY|T], X, Y, C1, C).

test(map_json_and_service_questions, [setup((fresh, office_session))]) :-
    use_module(library(domus_kb_serve)),
    domus_kb_serve:kb_map_json(json(Pairs)),
    memberchk(instances=Is, Pairs),
    findall(Id-Class, ( member(json(I), Is), memberchk(id=Id, I), memberchk(class=Class, I) ), L),
    assertion(L == [chair_1-chair, dining_table_1-dining_table]),
    memberchk(robot_yaw=Yaw, Pairs), assertion(Yaw =:= 0),       % the office frame's identity pose
    % robot_yaw is the yaw of the base's x axis: a quarter turn (base x is map y)
    hand_recognition_quarter_turn,
    domus_kb_serve:kb_map_json(json(Pairs2)),
    memberchk(robot_yaw=Yaw2, Pairs2), assertion(abs(Yaw2 - pi/2) < 1e-9),
    assertion(domus_serve:question(place_for(_, _, _))),
    assertion(\+ domus_serve:question(perceive(_, _, _))),
    assertion(domus_serve:place_for(glass, dining_table_1, _)).

% The service's hook with the cloud options of POST /perceive: read with the load options,
% levelled with the scene options (here the camera's height and pitch instead of estimating).
test(perceive_hook_with_cloud_options, [setup(fresh)]) :-
    kb_test_root(Root),
    atomic_list_concat([Root, 'data/pcl/office1.pcd'], /, P),
    domus_serve:perceive(P, identity, [load([]), scene([camera_height(1.35), pitch(32)])]),
    map_last_observation(N), assertion(N == 1),
    assertion(map_instance(_, _, present)),
    catch(domus_serve:perceive(P, identity, [load([fx(0)]), scene([])]), E, true),
    assertion(subsumes_term(error(domain_error(fx, 0), _), E)),
    map_last_observation(N2), assertion(N2 == 1).

:- end_tests(office_frame).

:- begin_tests(learn40_real_table_top, [setup(fresh), cleanup(fresh)]).

% The shared data: $DOMUS_SHARED_DIR, else ../shared next to the checkout (as the C++ tests'
% DOMUS_SHARED_DIR), else ../../shared (a worktree under <work>/wt/).
shared_dir(D) :-
    getenv('DOMUS_SHARED_DIR', D), D \== '', !.
shared_dir(D) :-
    kb_test_root(Root),
    member(Rel, ['../shared', '../../shared']),
    atomic_list_concat([Root, Rel], /, D),
    exists_directory(D), !.

learn40(P) :-
    shared_dir(D),
    atomic_list_concat([D, 'data/real/rgbd/mosd/learn40.pcd'], /, P).

have_learn40 :- learn40(P), exists_file(P).

% The floor is not in view, so the levelling estimator takes the table top for the floor
% (docs/knowledge_base.md). Its rotation is kept and the frame raised by 0.75 m, an assumed
% table height: T = translate_z(0.75) * T_estimated.
learn40_transform(C, T) :-
    domus_scene(C, scene(T0, _, _, _), []),
    T0 = [A,B,Cc,D,E,F,G,H,I,J,K,Tz0|R],
    Tz is Tz0 + 0.75,
    T = [A,B,Cc,D,E,F,G,H,I,J,K,Tz|R].

test(glass_on_table_points_away_from_objects, [condition(have_learn40), setup(fresh)]) :-
    learn40(P),
    domus_load_cloud(P, C),
    learn40_transform(C, T),
    domus_scene(C, Scene, [transform(T)]),
    horizontal_at(Scene, 0.75, Top),
    furniture_term(f0, dining_table, Top, F),
    perceive(recognition(Scene, [F]), identity, [cloud(C)]),
    once(place_for(glass, S, point(X, Y, Z))),
    assertion(S == dining_table_1),
    assertion(abs(Z - 0.75) < 0.02),
    object_radius(glass, R),
    % all points within the glass's radius, from 3 cm below the top to 40 cm above
    Z0 is Z - 0.03, Z1 is Z + 0.40,
    domus:'$domus_labels_near'(C, T, point(X, Y), R, Z0, Z1, Counts),
    assertion(Counts \== []),
    forall(member(L-_, Counts), assertion(L < 20)),          % no object point
    aggregate_all(sum(N), ( member(L-N, Counts), between(1, 9, L) ), OnTable),
    aggregate_all(sum(N), member(_-N, Counts), All),
    assertion(OnTable > 100),                                % a seen patch of table
    assertion(OnTable >= 0.95 * All).

% The issue's "done when" on learn40, as a new user runs it: `domus ask` with the frame and
% the transform above in a file (the floor is not in view), the furniture recognised by the
% real recogniser, the answer as JSON; its point lies on table points, away from objects.
test(domus_ask_json_on_learn40, [condition(have_learn40), setup(fresh)]) :-
    learn40(P),
    domus_load_cloud(P, C),
    learn40_transform(C, T),
    tmp_kb_file('learn40_transform.txt', TF),
    setup_call_cleanup(open(TF, write, Out),
                       forall(between(0, 3, Row),
                              ( forall(between(0, 3, Col),
                                       ( N is Row * 4 + Col, nth0(N, T, V),
                                         format(Out, "~15f ", [V]) )),
                                nl(Out) )),
                       close(Out)),
    domus_cli(CLI),
    process_create(CLI, [ask, 'place_for(glass, S, P)', '--scene', P, '--transform', TF, '--json'],
                   [stdout(pipe(JOut)), stderr(pipe(JErr)), process(Pid)]),
    json_read_dict(JOut, J),
    close(JOut),
    read_string(JErr, _, ErrText), close(JErr),
    process_wait(Pid, Status),
    assertion(Status == exit(0)),
    (   Status == exit(0) -> true ; format(user_error, "~s~n", [ErrText]) ),
    assertion(length(J.transform, 16)),
    J.solutions = [First|_],
    assertion(First.'S' == "dining_table_1"),
    First.'P' = [X, Y, Z],
    assertion(abs(Z - 0.75) < 0.02),
    object_radius(glass, R),
    Z0 is Z - 0.03, Z1 is Z + 0.40,
    domus:'$domus_labels_near'(C, T, point(X, Y), R, Z0, Z1, Counts),
    forall(member(L-_, Counts), assertion(L < 20)),
    aggregate_all(sum(K), ( member(L-K, Counts), between(1, 9, L) ), OnTable),
    assertion(OnTable > 100).

domus_cli(CLI) :-
    (   getenv('DOMUS_CLI', CLI), CLI \== '' -> true
    ;   kb_test_root(Root), atomic_list_concat([Root, 'build/bin/domus'], /, CLI)
    ).

:- end_tests(learn40_real_table_top).

:- begin_tests(query_examples).

:- use_module(library(process)).
:- use_module(library(readutil)).

example(F) :-
    kb_test_root(Root),
    atomic_list_concat([Root, 'queries/*.pl'], /, Pat),
    expand_file_name(Pat, Fs),
    member(F, Fs),
    \+ sub_atom(F, _, _, 0, 'office_example.pl').

% Every example in queries/ runs and prints its answers (what each prints is checked by
% the first line it must contain).
expected_output('place_for_glass.pl', "glass on dining_table_1 at point(").
expected_output('sit_and_lie.pl', "person can sit on chair_1").
expected_output('surfaces.pl', "supporting surface dining_table_1").
expected_output('near_and_region.pl', "dining_table_1 is in the region").
expected_output('moved_chair.pl', "updated(chair_2,0.29").
expected_output('ontology.pl', "centre_table is a table").

test(runs, [forall(example(F))]) :-
    kb_test_root(Root),
    atomic_list_concat([Root, prolog], /, Lib),
    atom_concat('library=', Lib, LibOpt),
    process_create(path(swipl), ['-p', LibOpt, F],
                   [stdout(pipe(Out)), stderr(pipe(Err)), process(Pid)]),
    read_string(Out, _, Text), close(Out),
    read_string(Err, _, ErrText), close(Err),
    process_wait(Pid, Status),
    (   Status == exit(0) -> true ; format(user_error, "~w:~n~s~n", [F, ErrText]) ),
    assertion(Status == exit(0)),
    file_base_name(F, Base),
    assertion(expected_output(Base, _)),
    expected_output(Base, Expect),
    assertion(sub_string(Text, _, _, _, Expect)).

:- end_tests(query_examples).

% Numeric arguments of the queries: a bad one is an error, not a query that silently fails
% (the fuzzing found furniture_near/4 with a radius of -1, NaN or inf, and a box with a NaN,
% answering nothing).  The map holds a table at (2, 0), so a check that let a bad value
% through could not hide behind an empty map.
:- begin_tests(query_bad_input, [setup(fresh), cleanup(fresh)]).

table_map :-
    fresh,
    floor_part(Fl),
    table_parts(1.5, -0.4, 2.5, 0.4, 0.75, T),
    perceive_parts([Fl|T], [dining_table-0.75]).

% raises(:Goal, +Error): Goal raises an error that Error subsumes.
raises(Goal, Error) :-
    catch(Goal, E, true),
    assertion(nonvar(E)),
    assertion(subsumes_term(Error, E)).

test(near_radius, [setup(table_map)]) :-
    assertion(furniture_near(point(0, 0, 0), 3, dining_table_1, _)),
    NaN is nan, Inf is inf,
    forall(member(R, [-1, -0.5, NaN, Inf]),
           raises(furniture_near(point(0, 0, 0), R, _, _),
                  error(domain_error(radius, R), context(furniture_near/4, _)))),
    raises(furniture_near(point(0, 0, 0), far, _, _), error(type_error(number, far), _)),
    raises(furniture_near(point(0, 0, 0), _, _, _), error(instantiation_error, _)),
    assertion(\+ furniture_near(point(0, 0, 0), 0, _, _)).      % zero is a radius

test(near_point, [setup(table_map)]) :-
    NaN is nan, NInf is -inf,
    P1 = point(NaN, 0, 0),
    raises(furniture_near(P1, 3, _, _), error(domain_error(point, P1), context(furniture_near/4, _))),
    P2 = 1-NInf,
    raises(furniture_near(P2, 3, _, _), error(domain_error(point, P2), _)),
    P3 = point(1.0e300, 0, 0),                                  % was: float overflow in is/2
    raises(furniture_near(P3, 3, _, _), error(domain_error(point, P3), _)),
    raises(furniture_near(point(0, 0, z), 3, _, _), error(type_error(number, z), _)),
    raises(furniture_near(_, 3, _, _), error(instantiation_error, _)),
    raises(furniture_near(here, 3, _, _), error(type_error(point, here), _)).

test(region_box, [setup(table_map)]) :-
    assertion(furniture_in_region(box(0, -1, 3, 1), dining_table_1)),
    NaN is nan, Inf is inf,
    B1 = box(0, 0, NaN, 1),
    raises(furniture_in_region(B1, _), error(domain_error(region, B1), context(furniture_in_region/2, _))),
    B2 = box(0, -1, Inf, 1),
    raises(furniture_in_region(B2, _), error(domain_error(region, B2), _)),
    raises(furniture_in_region(box(0, 0, a, 1), _), error(type_error(number, a), _)),
    raises(furniture_in_region(_, _), error(instantiation_error, _)).

test(region_polygon, [setup(table_map)]) :-
    assertion(furniture_in_region(polygon([0-(-1), 3-(-1), 3-1, 0-1]), dining_table_1)),
    P1 = polygon([0-0, 3-1]),                                   % was: failed silently
    raises(furniture_in_region(P1, _), error(domain_error(region, P1), _)),
    raises(furniture_in_region(polygon([0-0, 3-1, corner]), _), error(type_error(pair, corner), _)),
    raises(furniture_in_region(polygon([0-0, 3-1, 2-y]), _), error(type_error(number, y), _)),
    NaN is nan,
    P2 = polygon([0-0, 3-0, 3-NaN]),
    raises(furniture_in_region(P2, _), error(domain_error(region, P2), _)),
    P3 = polygon([0-0, 1.0e300-0, 3-1]),                        % was: float overflow in is/2
    raises(furniture_in_region(P3, _), error(domain_error(region, P3), _)),
    raises(furniture_in_region(polygon([0-0, 3-0|_]), _), error(instantiation_error, _)).

test(reach_upside_down, [setup(table_map)]) :-
    R = reach(1.0, 0.5),                                        % was: no surface, silently
    raises(supporting_surface(_, [R]), error(domain_error(reach, R), _)),
    raises(place_for(glass, _, _, [R]), error(domain_error(reach, R), _)),
    assertion(supporting_surface(dining_table_1, [reach(0.7, 0.8)])).      % Min < Max: fine

test(supporting_surface_refuses_free_spot_margins, [setup(table_map)]) :-
    % clutter_margin and edge_margin are place_for/4's: supporting_surface/2 ignored them
    raises(supporting_surface(_, [edge_margin(0.1)]),
           error(domain_error(query_option, edge_margin(0.1)), context(supporting_surface/2, _))),
    assertion(supporting_surface(dining_table_1, [max_tilt_deg(10)])),
    assertion(place_for(glass, dining_table_1, _, [edge_margin(0.1)])).

test(explain_unbound_goal, [setup(table_map)]) :-
    raises(explain(_, _), error(instantiation_error, context(explain/2, _))),
    raises(explain(foo(1), _), error(domain_error(explainable_goal, foo(1)), _)),
    R = reach(0.8, 0.8),                                        % as the settings: Min < Max
    raises(place_for(glass, _, _, [R]), error(domain_error(reach, R), _)).

% An unknown agent is an error naming the query; a known agent without the posture (the robot
% does not lie down) has no answer: it was an existence error saying "robot-lying does not exist".
test(can_lie_names_itself, [setup(table_map)]) :-
    raises(can_lie(dog, _, _),
           error(existence_error(agent_posture, dog-lying), context(can_lie/3, _))),
    assertion(\+ can_lie(robot, _, _)).

% An agent_posture/3 fact added by a user is checked when used (it gave type_error(evaluable,
% a/0) from >=/2, or no answer at all for a missing min_area).
test(bad_agent_posture_fact, [setup(table_map), cleanup(retractall(domus_queries:agent_posture(child, _, _)))]) :-
    forall(member(Req, [[heights(a, 0.5), min_area(0.01)], foo, [heights(0.2, 0.5)],
                        [heights(0.6, 0.5), min_area(0.01)], [heights(0.2, 0.5), min_area(-1)]]),
           ( retractall(domus_queries:agent_posture(child, _, _)),
             assertz(domus_queries:agent_posture(child, sitting, Req)),
             raises(can_sit(child, _, _),
                    error(domain_error(agent_posture, agent_posture(child, sitting, Req)),
                          context(can_sit/3, _))) )),
    retractall(domus_queries:agent_posture(child, _, _)),
    assertz(domus_queries:agent_posture(child, sitting, [heights(0.2, 0.9), min_area(0.01)])),
    findall(F, can_sit(child, F, _), Fs),
    findall(F, can_sit(person, F, _), Ps),
    assertion(Fs == Ps).

:- end_tests(query_bad_input).
