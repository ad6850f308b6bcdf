/*  Tests of library(domus_recognise): similarity from Prolog, the paper's worked example
    (Table 4: a dining table and a chair), errors, and a real frame.
    Run: DOMUS_LIB_DIR=build/lib scripts/run-plunit tests/prolog/test_recognition.plt
*/
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(apply)).

:- dynamic test_root/1.
:- prolog_load_context(directory, Dir),
   file_directory_name(Dir, Tests),
   file_directory_name(Tests, Root),
   retractall(test_root(_)), assertz(test_root(Root)),
   atomic_list_concat([Root, prolog], /, Lib),
   (   user:file_search_path(library, Lib) -> true
   ;   asserta(user:file_search_path(library, Lib))
   ).
:- use_module(library(domus)).
:- use_module(library(domus_models)).
:- use_module(library(domus_recognise)).

rect(CX, CY, SX, SY, [X0-Y0, X1-Y0, X1-Y1, X0-Y1]) :-
    X0 is CX - SX / 2, X1 is CX + SX / 2, Y0 is CY - SY / 2, Y1 is CY + SY / 2.

pca_y_long([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]).

% The scene of Table 4 / Fig. 14a as extracted components: the table's top H0 with one leg
% seen (V02 in the paper, a leg), the chair's seat H01 with its backrest V01 rising above it.
% The robot stands at the base origin, the table 2 m ahead, the chair to its front right.
table4_components([H0, H1, V1, L0]) :-
    pca_y_long(P),
    rect(2.0, 0.3, 1.4, 0.8, F0), rect(1.8, -0.9, 0.42, 0.42, F1),
    rect(2.02, -0.9, 0.03, 0.42, FV), rect(1.4, -0.05, 0.04, 0.04, FL),
    H0 = component(h0, horizontal, [height(0.75), height_dev(0.006), area(1.1),
                   center(point(2.0, 0.3, 0.75)), z_min(0.73), z_max(0.77),
                   pca_vectors(P), footprint(F0)]),
    H1 = component(h1, horizontal, [height(0.46), height_dev(0.012), area(0.17),
                   center(point(1.8, -0.9, 0.46)), z_min(0.44), z_max(0.48),
                   pca_vectors(P), footprint(F1)]),
    V1 = component(v0, vertical, [height(0.69), height_dev(0.12), area(0.16),
                   center(point(2.02, -0.9, 0.69)), z_min(0.48), z_max(0.90), footprint(FV)]),
    L0 = component(l0, leg, [height(0.40), height_dev(0.17), area(0.04),
                   center(point(1.4, -0.05, 0.40)), z_min(0.10), z_max(0.70), footprint(FL)]).

table4_scene(scene([], given, Cs, [])) :- table4_components(Cs).

% Instance models of the six pieces of the paper's lab (§4: one model per piece). The paper
% gives no feature values; these are ordinary pieces (docs/recognition.md, "Table 4"): a
% 0.75 m dining table, a 1.0 m chest of drawers, a 0.46 m chair, a 0.45 m centre table, a
% 0.42 m couch and a low 0.35 m platform bed. Epsilon = 10 % of each value.
lab_models([lab_table, lab_chest, lab_chair, lab_centre_table, lab_couch, lab_bed]).
make_lab_models :-
    Legs = [leg1-[height(0.40), height_dev(0.17), area(0.04)],
            leg2-[height(0.40), height_dev(0.17), area(0.04)],
            leg3-[height(0.40), height_dev(0.17), area(0.04)],
            leg4-[height(0.40), height_dev(0.17), area(0.04)]],
    Opts = [tolerance(0.1), min_epsilon(0.002)],
    domus_instance_model(dining_table, lab_table,
                         [top-[height(0.75), height_dev(0.006), area(1.1)]|Legs], Opts),
    domus_instance_model(chest_of_drawers, lab_chest,
                         [top-[height(1.0), height_dev(0.006), area(0.6)]], Opts),
    domus_instance_model(chair, lab_chair,
                         [seat-[height(0.46), height_dev(0.012), area(0.17)],
                          backrest-[height(0.69), height_dev(0.12), area(0.16)]], Opts),
    domus_instance_model(centre_table, lab_centre_table,
                         [top-[height(0.45), height_dev(0.006), area(0.5)]], Opts),
    domus_instance_model(couch, lab_couch,
                         [seat-[height(0.42), height_dev(0.02), area(0.9)]], Opts),
    domus_instance_model(bed, lab_bed,
                         [mattress-[height(0.35), height_dev(0.05), area(3.0)]], Opts).

piece(Fs, Main, F) :-
    member(F, Fs),
    F = furniture(_, _, _, P),
    memberchk(main(Main), P), !.

candidate_classes(furniture(_, _, _, P), Classes) :-
    memberchk(candidates(Cs), P),
    findall(C, member(candidate(C, _), Cs), Cl0),
    msort(Cl0, Classes).

hypotheses(furniture(_, _, _, P), Class, Hs) :-
    memberchk(explanation(E), P),
    findall(h(V, S, Ok, R), member(hypothesis(Class, V, _, S, Ok, R, _, _, _), E), Hs).

:- begin_tests(domus_recognise).

test(component_similarity_eq6_8) :-
    % d_height = (|0.46 - 0.56| - 0.04) / 0.46; weights of Table 1 normalised by 1.05
    C = component(x, horizontal, [height(0.56), height_dev(0.01), area(0.18), center(point(0, 0, 0.56))]),
    domus_component_similarity(C, chair, seat, S, [terms(T)]),
    Dh is 0.06 / 0.46,
    Expected is 1 - (0.65 / 1.05) * Dh,
    abs(S - Expected) < 1e-9,
    T = [D1, D2, D3], abs(D1 - Dh) < 1e-9, D2 =:= 0, D3 =:= 0.

test(component_similarity_earlier_paper) :-
    C = component(x, horizontal, [height(0.56), height_dev(0.01), area(0.18), center(point(0, 0, 0.56))]),
    domus_component_similarity(C, chair, seat, S, [method(earlier_paper)]),
    % 1/2 (1 - 0.10 / 1.0) + 1/4 * 1 + 1/4 * 1
    abs(S - 0.95) < 1e-9.

test(type_mismatch_is_zero) :-
    C = component(x, vertical, [height(0.46), height_dev(0.01), area(0.18), center(point(0, 0, 0.46))]),
    domus_component_similarity(C, chair, seat, S),
    S =:= 0.

test(table4_lab_models, [setup(make_lab_models)]) :-
    table4_scene(Scene),
    lab_models(Ms),
    % max_occlusion(1.0), max_area_excess(1.0e9): no main-area gates, the paper's
    % procedure (the gates are ours)
    domus_recognise(Scene, recognition(Scene, Fs), [models(Ms), max_occlusion(1.0), max_area_excess(1.0e9)]),
    length(Fs, 2),
    piece(Fs, h0, T), piece(Fs, h1, C),
    % node similarity: H0 is a candidate for the table and the chest of drawers only,
    % H01 for the chair, the centre table and the couch only
    candidate_classes(T, [lab_chest, lab_table]),
    candidate_classes(C, [lab_centre_table, lab_chair, lab_couch]),
    % G0 has a leg: no view of the chest of drawers can hold it ("No match")
    hypotheses(T, lab_chest, HC), HC \== [],
    forall(member(h(_, _, Ok, _), HC), Ok == false),
    % G1's vertical plane rises above the seat: no match with the centre table
    hypotheses(C, lab_centre_table, HT),
    forall(member(h(_, _, Ok2, _), HT), Ok2 == false),
    % ... and matches the backrest of the chair and of the couch; the chair scores higher
    T = furniture(_, lab_table, ST, TP),
    C = furniture(_, lab_chair, SC, CP),
    memberchk(matches(TM), TP), memberchk(match(top, h0, _), TM), memberchk(match(_, l0, SL), TM), SL > 0.5,
    memberchk(matches(CM), CP), memberchk(match(seat, h1, _), CM), memberchk(match(backrest, v0, _), CM),
    memberchk(candidates([candidate(lab_chair, SC), candidate(lab_couch, SCouch)|_]), CP),
    SCouch > 0, SCouch < SC,
    ST > 0.6, SC > 0.5,
    memberchk(view(full), TP),
    % the centre of the smallest rectangle around the top's footprint
    memberchk(position(point(PX, PY, PZ)), TP),
    abs(PX - 2.0) < 1e-9, abs(PY - 0.3) < 1e-9, abs(PZ - 0.75) < 1e-9.

test(table4_category_models) :-
    table4_scene(Scene),
    domus_recognise(Scene, recognition(_, Fs), [models([dining_table, chair, couch, centre_table, bed, chest_of_drawers]),
                                                max_occlusion(1.0), max_area_excess(1.0e9)]),
    piece(Fs, h0, furniture(f0, dining_table, _, TP)),
    piece(Fs, h1, furniture(f1, chair, _, CP)),
    % with the wider category tolerances more models pass the 0.6 node threshold, but the
    % graphs decide the same
    candidate_classes(furniture(_, _, _, TP), TC), memberchk(chest_of_drawers, TC),
    candidate_classes(furniture(_, _, _, CP), CC), subtract([chair, centre_table, couch], CC, []),
    memberchk(yaw(Yaw), CP), abs(abs(Yaw) - pi) < 0.2.   % the chair's front faces the robot

test(area_gate_drops_large_models) :-
    % by default a 0.17 m2 seat cannot be a couch (smallest main area 0.4 m2, at most 50 %
    % of it hidden): only models whose main plane may be that small stay candidates
    table4_scene(Scene),
    domus_recognise(Scene, recognition(_, Fs), []),
    piece(Fs, h1, furniture(_, chair, _, P)),
    candidate_classes(furniture(_, _, _, P), Cl),
    \+ memberchk(couch, Cl), \+ memberchk(bed, Cl), memberchk(chair, Cl).

test(threshold_option) :-
    table4_scene(Scene),
    domus_recognise(Scene, recognition(_, Fs), [candidate_threshold(0.99), models([chair])]),
    Fs = [furniture(f0, chair, _, P)],
    memberchk(main(h1), P).

test(unknown_below_min_score) :-
    table4_scene(Scene),
    domus_recognise(Scene, recognition(_, Fs), [min_score(0.95), models([chair])]),
    Fs = [furniture(_, unknown, _, P)],
    memberchk(candidates([candidate(chair, S)]), P), S < 0.95.

test(score_graph) :-
    table4_components(Cs),
    domus_score_graph(Cs, h1, couch, furniture(_, couch, S, P), []),
    S > 0, memberchk(view(V), P), V \== full.

test(json_dict, [nondet]) :-
    table4_scene(Scene),
    domus_recognise(Scene, R, []),
    domus_recognition_dict(R, _{furniture: [D|_]}),
    _{id: f0, class: _, score: _, view: _, main: _, main_seen: true, matches: [_|_],
      position: [_, _, _], yaw: _, candidates: [_|_]} :< D.

test(instance_from_furniture) :-
    table4_scene(Scene),
    domus_recognise(Scene, recognition(_, Fs), [models([chair])]),
    Fs = [F],
    domus_instance_from_furniture(F, this_chair, []),
    domus_model_vertex(this_chair, seat, _, _, Feat, _),
    memberchk(height(0.46, _), Feat),
    domus_unload_model(this_chair).

% Inputs left unbound are instantiation errors (they picked an arbitrary model, vertex, main
% component or furniture); wrong terms and options are type or domain errors, not failures.
test(unbound_and_malformed_inputs) :-
    H = component(h0, horizontal, [height(0.45), height_dev(0.01), area(0.2), center(point(1,0,0.45))]),
    Goals = [ domus_component_similarity(H, _, seat, _),
              domus_component_similarity(H, chair, _, _),
              domus_score_graph([H], _, chair, _, []),
              domus_furniture_property(_, _),
              domus_recognition_dict(_, _) ],
    forall(member(G, Goals),
           (   catch(G, E, true),
               assertion(subsumes_term(error(instantiation_error, _), E))
           )),
    catch(domus_component_similarity(H, chair, seat, _, [foo]), E1, true),
    assertion(subsumes_term(error(domain_error(domus_similarity_option, foo), _), E1)),
    catch(domus_component_similarity(H, chair, seat, _, [method(foo)]), E1m, true),
    assertion(subsumes_term(error(domain_error(method, foo), context(domus_component_similarity/5, _)), E1m)),
    catch(domus_score_graph([H], h0, chair, _, foo), E2, true),
    assertion(subsumes_term(error(type_error(list, foo), _), E2)),
    catch(domus_furniture_property(foo, _), E3, true),
    assertion(subsumes_term(error(type_error(furniture, foo), _), E3)),
    catch(domus_recognition_dict(foo, _), E4, true),
    assertion(subsumes_term(error(type_error(recognition, foo), _), E4)).

% NaN is a number outside every domain (it was a type_error); a bad option of
% domus_score_graph/5 is named alone (it was the list of all the bad ones).
test(nan_options_and_bad_score_graph_option) :-
    table4_scene(Scene),
    NaN is nan,
    catch(domus_recognise(Scene, _, [min_score(NaN)]), E1, true),
    assertion(subsumes_term(error(domain_error(min_score, _), context(domus_recognise/3, _)), E1)),
    Scene = scene(_, _, Cs, _),
    Cs = [component(Id, _, _)|_],
    catch(domus_score_graph(Cs, Id, chair, _, [foo(1)]), E2, true),
    assertion(subsumes_term(error(domain_error(domus_recognise_option, foo(1)), _), E2)).

test(instance_from_unbound_furniture, [throws(error(instantiation_error, _))]) :-
    domus_instance_from_furniture(_, n1, []).
test(instance_from_furniture_not_a_term, [throws(error(type_error(furniture, foo), _))]) :-
    domus_instance_from_furniture(foo, n1, []).

test(bad_option, [throws(error(type_error(float, abc), _))]) :-
    table4_scene(Scene),
    domus_recognise(Scene, _, [min_score(abc)]).

test(yaw_from_normal_option) :-
    table4_scene(Scene),
    domus_recognise(Scene, recognition(_, Fs), [yaw_from_normal(false)]),
    piece(Fs, h1, furniture(_, chair, _, _)).

test(bad_boolean, [throws(error(domain_error(yaw_from_normal, maybe), _))]) :-
    table4_scene(Scene),
    domus_recognise(Scene, _, [yaw_from_normal(maybe)]).

% A 1.94 m x 0.91 m mattress at 0.58 m, its headboard rising to 0.93 m, and its near side
% joined to the headboard's post: z up to 0.93 m, but mean 0.35 m and deviation 0.166 m, so
% the bulk of its points ends at the mattress (the C++ test
% Recognition.ASidesBulkEndsAtTheMattressEvenWithAPostOnIt has the same scene).
bed_post_scene(scene([], given, [H0, V0, V1], [])) :-
    rect(3.0, 0.6, 1.94, 0.91, F0), rect(3.97, 0.6, 0.004, 0.91, FH), rect(3.0, 0.145, 1.94, 0.004, FS),
    H0 = component(h0, horizontal, [height(0.58), height_dev(0.02), area(1.765),
                   center(point(3.0, 0.6, 0.58)), z_min(0.55), z_max(0.61),
                   pca_vectors([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]), footprint(F0)]),
    V0 = component(v0, vertical, [height(0.745), height_dev(0.107), area(0.337),
                   center(point(3.97, 0.6, 0.745)), z_min(0.56), z_max(0.93),
                   normal_xy(-1.0-0.0), footprint(FH)]),
    V1 = component(v1, vertical, [height(0.35), height_dev(0.166), area(1.61),
                   center(point(3.0, 0.145, 0.35)), z_min(0.10), z_max(0.93),
                   normal_xy(0.0-(-1.0)), footprint(FS)]).

test(bulk_top_option) :-
    bed_post_scene(Scene),
    domus_recognise(Scene, recognition(_, F1), []),
    piece(F1, h0, furniture(_, bed, _, _)),
    domus_recognise(Scene, recognition(_, F2), [bulk_top(false)]),
    piece(F2, h0, furniture(_, Class, _, _)),
    Class \== bed.

test(bad_bulk_top, [throws(error(domain_error(bulk_top, 1), _))]) :-
    table4_scene(Scene),
    domus_recognise(Scene, _, [bulk_top(1)]).

test(own_rising_planes_option) :-
    table4_scene(Scene),
    domus_recognise(Scene, recognition(_, Fs), [own_rising_planes(false)]),
    piece(Fs, h1, furniture(_, chair, _, _)).

test(bad_own_rising_planes, [throws(error(domain_error(own_rising_planes, yes), _))]) :-
    table4_scene(Scene),
    domus_recognise(Scene, _, [own_rising_planes(yes)]).

% A chest of drawers seen square from its front (0.9 m x 0.5 m top at 0.78 m, the front's right
% third hidden): its sides, edge-on, leave the view and the chest wins; with the rule off
% (unseen_face_min_angle(90)) its top alone is a dining table (the C++ test
% Recognition.ABoxsSidesSeenEdgeOnLeaveTheView has the same scene). The 0.6 m of front that are
% seen would rule the table out as a closed panel; closed_panel_min_length(10) leaves that out.
chest_front_scene(scene([], given, [H0, V0], [])) :-
    pca_y_long(P),
    rect(3.0, 0.0, 0.5, 0.9, F0), rect(2.75, -0.15, 0.004, 0.6, FV),
    H0 = component(h0, horizontal, [height(0.78), height_dev(0.005), area(0.45),
                   center(point(3.0, 0.0, 0.78)), z_min(0.76), z_max(0.80),
                   pca_vectors(P), footprint(F0)]),
    V0 = component(v0, vertical, [height(0.445), height_dev(0.199), area(0.414),
                   center(point(2.75, -0.15, 0.445)), z_min(0.10), z_max(0.79),
                   normal_xy(-1.0-0.0), footprint(FV)]).

test(unseen_face_min_angle_option) :-
    chest_front_scene(Scene),
    domus_recognise(Scene, recognition(_, F1), [closed_panel_min_length(10)]),
    piece(F1, h0, furniture(_, chest_of_drawers, _, _)),
    domus_recognise(Scene, recognition(_, F2), [unseen_face_min_angle(90), closed_panel_min_length(10)]),
    piece(F2, h0, furniture(_, dining_table, _, _)),
    domus_recognise(Scene, recognition(_, F3), [unseen_face_min_angle(90)]),
    piece(F3, h0, furniture(_, chest_of_drawers, _, _)).

test(bad_unseen_face_min_angle, [throws(error(domain_error(_, _), _))]) :-
    table4_scene(Scene),
    domus_recognise(Scene, _, [unseen_face_min_angle(120)]).

test(bad_closed_panel_min_length, [throws(error(domain_error(_, _), _))]) :-
    table4_scene(Scene),
    domus_recognise(Scene, _, [closed_panel_min_length(-0.5)]).

test(bad_main_height_margin, [throws(error(domain_error(_, _), _))]) :-
    table4_scene(Scene),
    domus_recognise(Scene, _, [main_height_margin(-0.1)]).

test(bad_box_clutter_max_width, [throws(error(domain_error(_, _), _))]) :-
    table4_scene(Scene),
    domus_recognise(Scene, _, [box_clutter_max_width(-0.3)]).

test(bad_clutter_min_area_ratio, [throws(error(domain_error(_, _), _))]) :-
    table4_scene(Scene),
    domus_recognise(Scene, _, [clutter_min_area_ratio(0.5)]).

test(bad_rising_side_min_length, [throws(error(domain_error(_, _), _))]) :-
    table4_scene(Scene),
    domus_recognise(Scene, _, [rising_side_min_length(-0.5)]).

% the culprit is the option and its value, not the component list
test(bad_option_culprit, [throws(error(domain_error(touch_distance, -1), _))]) :-
    table4_scene(Scene),
    domus_recognise(Scene, _, [touch_distance(-1)]).

test(bad_raised_top_min_width, [throws(error(domain_error(raised_top_min_width, -0.07), _))]) :-
    table4_scene(Scene),
    domus_recognise(Scene, _, [raised_top_min_width(-0.07)]).

test(bad_clutter_max_rise_type, [throws(error(type_error(_, _), _))]) :-
    table4_scene(Scene),
    domus_recognise(Scene, _, [clutter_max_rise(high)]).

test(bad_band_min_aspect, [throws(error(domain_error(_, _), _))]) :-
    table4_scene(Scene),
    domus_recognise(Scene, _, [band_min_aspect(0.5)]).

test(bad_main_height_margin_type, [throws(error(type_error(_, _), _))]) :-
    table4_scene(Scene),
    domus_recognise(Scene, _, [main_height_margin(wide)]).

% A couch (seat h0, backrest v0, front v1) and a plane h1 on its backrest's top edge that a
% chest of drawers would take with the backrest as its front: h1 is part of the couch.
couch_and_top_scene(scene([], given, [H0, H1, V0, V1], [])) :-
    pca_y_long(P),
    rect(3.0, 0.0, 0.6, 2.0, F0), rect(3.45, 0.0, 0.5, 1.4, F1),
    H0 = component(h0, horizontal, [height(0.43), height_dev(0.005), area(1.2),
                   center(point(3.0, 0.0, 0.43)), z_min(0.42), z_max(0.44),
                   pca_vectors(P), footprint(F0)]),
    H1 = component(h1, horizontal, [height(0.85), height_dev(0.005), area(0.7),
                   center(point(3.45, 0.0, 0.85)), z_min(0.84), z_max(0.86),
                   pca_vectors(P), footprint(F1)]),
    V0 = component(v0, vertical, [height(0.64), height_dev(0.121), area(0.84),
                   center(point(3.3, 0.0, 0.64)), z_min(0.43), z_max(0.85),
                   normal_xy(-1.0-0.0), footprint([3.3-(-1.0), 3.3-1.0])]),
    V1 = component(v1, vertical, [height(0.25), height_dev(0.087), area(0.6),
                   center(point(2.7, 0.0, 0.25)), z_min(0.10), z_max(0.40),
                   normal_xy(-1.0-0.0), footprint([2.7-(-1.0), 2.7-1.0])]).

test(part_of_property) :-
    couch_and_top_scene(Scene),
    domus_recognise(Scene, recognition(_, Fs), []),
    once(( member(furniture(CId, couch, _, CP), Fs), memberchk(main(h0), CP) )),
    once(( member(furniture(_, unknown, _, TP), Fs), memberchk(main(h1), TP) )),
    memberchk(part_of(CId), TP),
    \+ memberchk(part_of(_), CP),
    domus_recognition_dict(recognition(Scene, Fs), _{furniture: Ds}),
    include([D]>>get_dict(main, D, h1), Ds, [D1]),
    get_dict(part_of, D1, Owner),
    assertion(Owner == CId).

test(scene_input_rejects_extraction_options, [throws(error(domain_error(domus_recognise_option, camera_height(1.2)), _))]) :-
    table4_scene(Scene),
    domus_recognise(Scene, _, [camera_height(1.2)]).

test(bad_range, [throws(error(domain_error(min_score, _), _))]) :-
    table4_scene(Scene),
    domus_recognise(Scene, _, [min_score(2.0)]).

test(bad_component, [throws(error(type_error(domus_component, foo), _))]) :-
    domus_recognise(scene([], given, [foo], []), _, []).

test(not_a_cloud, [throws(error(type_error(domus_cloud_or_scene, 42), _))]) :-
    domus_recognise(42, _, []).

test(unknown_model, [throws(error(existence_error(domus_model, no_such), _))]) :-
    table4_scene(Scene),
    domus_recognise(Scene, _, [models([no_such])]).

% Rule 26: a chest's front (0.8 m wide, 0.10-0.95 m, 3.4 m ahead) and no top, the sensor 1.3 m
% high (the transform's z): the front stands for the chest, its top unseen. The same C++ test:
% Recognition.AChestWhoseTopIsSeenEdgeOnStandsOnItsFront.
unseen_top_scene(TopCut, Scene) :-
    unseen_top_scene(TopCut, false, Scene).

unseen_top_scene(TopCut, TopHidden, scene(T, given, [V0], [])) :-
    T = [1.0, 0.0, 0.0, 0.0,  0.0, 1.0, 0.0, 0.0,  0.0, 0.0, 1.0, 1.3,  0.0, 0.0, 0.0, 1.0],
    rect(3.4, 0.0, 0.004, 0.8, F),
    V0 = component(v0, vertical, [height(0.525), height_dev(0.245), area(0.68),
                   center(point(3.4, 0.0, 0.525)), z_min(0.10), z_max(0.95),
                   pca_vectors([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]]),
                   normal_xy(-1.0-0.0), top_cut(TopCut), top_hidden(TopHidden),
                   footprint(F)]).

test(unseen_top_from_the_transform) :-
    unseen_top_scene(false, Scene),
    domus_recognise(Scene, recognition(_, Fs), []),
    piece(Fs, v0, furniture(_, chest_of_drawers, Score, P)),
    memberchk(main_seen(false), P),
    memberchk(matches(Ms), P),
    assertion(\+ memberchk(match(top, _, _), Ms)),
    assertion(memberchk(match(front, v0, _), Ms)),
    assertion(Score < 0.8),
    domus_recognition_dict(recognition(Scene, Fs), _{furniture: [D]}),
    assertion(D.main_seen == false).

test(unseen_top_off_for_a_base_frame_scene) :-
    unseen_top_scene(false, scene(T, _, Cs, Ti)),
    domus_recognise(scene(T, identity, Cs, Ti), recognition(_, Fs), []),
    assertion(Fs == []).

test(unseen_top_needs_an_edge_on_view) :-
    unseen_top_scene(false, Scene),
    domus_recognise(Scene, recognition(_, Fs), [sensor_height(2.5)]),
    assertion(Fs == []).

test(unseen_top_not_when_cut_by_the_image) :-
    unseen_top_scene(true, Scene),
    domus_recognise(Scene, recognition(_, Fs), []),
    assertion(Fs == []).

test(unseen_top_not_when_hidden_by_a_nearer_surface) :-
    unseen_top_scene(false, true, Scene),
    domus_recognise(Scene, recognition(_, Fs), []),
    assertion(Fs == []).

test(bad_top_cut, [throws(error(type_error(bool, maybe), _))]) :-
    unseen_top_scene(maybe, Scene),
    domus_recognise(Scene, _, []).

test(bad_top_hidden, [throws(error(type_error(bool, perhaps), _))]) :-
    unseen_top_scene(false, perhaps, Scene),
    domus_recognise(Scene, _, []).

test(bad_sensor_height, [throws(error(type_error(float, high), _))]) :-
    unseen_top_scene(false, Scene),
    domus_recognise(Scene, _, [sensor_height(high)]).


% A hand-written component is checked property by property: a malformed or misspelt one is an
% error, not a default.
with_property(Old, New, scene(T, M, [component(Id, Ty, Ps0)], Ti), scene(T, M, [component(Id, Ty, Ps)], Ti)) :-
    (   Old == none
    ->  append(Ps0, [New], Ps)
    ;   selectchk(Old, Ps0, New, Ps)
    ).

bad_property(Old, New, E) :-
    unseen_top_scene(false, Scene0),
    with_property(Old, New, Scene0, Scene),
    catch((domus_recognise(Scene, _, []), E = none), error(E, _), true).

test(component_properties_checked) :-
    bad_property(pca_vectors(_), pca_vectors([[0.0, 1.0]]), E1),
    assertion(E1 == domain_error(pca_vectors, [[0.0, 1.0]])),
    bad_property(none, points(many), E2),
    assertion(E2 == type_error(integer, many)),
    bad_property(none, points(-3), E3),
    assertion(E3 == domain_error(points, -3)),
    bad_property(area(_), area(-0.5), E4),
    assertion(E4 == domain_error(area, -0.5)),
    bad_property(height_dev(_), height_dev(-0.1), E5),
    assertion(E5 == domain_error(height_dev, -0.1)),
    bad_property(z_min(_), z_min(1.2), E6),
    assertion(E6 = domain_error(domus_component, component(v0, vertical, _))),
    bad_property(none, colour(red), E7),
    assertion(E7 == domain_error(domus_component_property, colour(red))),
    bad_property(none, pca_values([1.0, 0.5]), E8),
    assertion(E8 == domain_error(pca_values, [1.0, 0.5])),
    bad_property(none, topcut, E9),
    assertion(E9 == type_error(domus_component_property, topcut)),
    % the unchanged scene is recognised, and so is one with points/1 and indices/1 added
    bad_property(none, points(340), E10),
    assertion(E10 == none),
    bad_property(none, indices([1, 2, 3]), E11),
    assertion(E11 == none).

:- end_tests(domus_recognise).
