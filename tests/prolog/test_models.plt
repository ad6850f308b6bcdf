/*  Tests of library(domus_models): the model files of models/ and the checks made when a
    model is loaded.  Run: scripts/run-plunit tests/prolog/test_models.plt
*/
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(apply)).

:- prolog_load_context(directory, Dir),
   file_directory_name(Dir, Tests),
   file_directory_name(Tests, Root),
   atomic_list_concat([Root, prolog], /, Lib),
   (   user:file_search_path(library, Lib) -> true
   ;   asserta(user:file_search_path(library, Lib))
   ).
:- use_module(library(domus_models)).
:- use_module(library(domus_views)).

:- dynamic tmp_dir/1.
tmp_path(Name, Path) :-
    (   tmp_dir(Dir) -> true
    ;   tmp_file(domus_models_plt, Dir), make_directory(Dir), assertz(tmp_dir(Dir))
    ),
    directory_file_path(Dir, Name, Path).

write_model(Name, Text, Path) :-
    tmp_path(Name, Path),
    setup_call_cleanup(open(Path, write, S), write(S, Text), close(S)).

% A sound two-vertex model; Fault-free text, used as the base of the bad ones.
good_text("model(stool, [kind(category)]).
main(stool, top).
vertex(stool, top, horizontal, seat, [height(0.6, 0.05), height_dev(0.01, 0.01), area(0.1, 0.05)], [faces(up)]).
vertex(stool, leg1, leg, leg, [height(0.3, 0.05), height_dev(0.1, 0.03), area(0.02, 0.01)], [relation(under)]).
edge(stool, top, leg1).
").

% fault_of(+Text, -Fault): loading Text raises a model fault Fault, stores nothing.
fault_of(Text, Fault) :-
    domus_unload_model(stool),
    write_model('bad.pl', Text, Path),
    catch(domus_load_model_file(Path), E, true),
    nonvar(E),
    E = error(domain_error(domus_model, model_fault(File, _, Fault)), context(_, Msg)),
    string(Msg),
    sub_atom(File, _, _, 0, 'bad.pl'),
    \+ domus_model(stool).

replace(Text, Old, New, Out) :-
    sub_string(Text, B, _, A, Old), !,
    sub_string(Text, 0, B, _, Pre),
    sub_string(Text, _, A, 0, Post),
    string_concat(Pre, New, T1),
    string_concat(T1, Post, Out).

:- begin_tests(domus_models).

test(six_category_models) :-
    findall(M, domus_model(M), Ms0), msort(Ms0, Ms),
    forall(member(M, [bed, centre_table, chair, chest_of_drawers, couch, dining_table]),
           memberchk(M, Ms)),
    forall(member(M, [bed, centre_table, chair, chest_of_drawers, couch, dining_table]),
           domus_model_property(M, kind(category))).

test(chair_graph, [nondet]) :-
    domus_model_main(chair, seat),
    domus_model_vertex(chair, backrest, vertical, backrest, F, P),
    memberchk(height(H, _), F), H > 0.5,
    memberchk(relation(above), P),
    aggregate_all(count, domus_model_vertex(chair, _, leg, _, _, _), 4),
    domus_model_property(chair, edges(5)).

% relation(rising): the couch's arms and the bed's headboard reach above the main plane from
% wherever they start; a misspelt relation is still a fault.
test(rising_relation, [nondet]) :-
    domus_model_vertex(couch, left_arm, vertical, side, _, P1),
    memberchk(relation(rising), P1),
    domus_model_vertex(bed, headboard, vertical, headboard, _, P2),
    memberchk(relation(rising), P2).

test(good_model_loads, [nondet]) :-
    good_text(T),
    write_model('stool.pl', T, Path),
    domus_load_model_file(Path),
    domus_model_property(stool, file(F)), sub_atom(F, _, _, 0, 'stool.pl'),
    domus_model_property(stool, vertices(2)),
    domus_unload_model(stool),
    \+ domus_model(stool).

test(unknown_type) :-
    good_text(T), replace(T, "leg1, leg, leg", "leg1, pole, leg", B),
    fault_of(B, unknown_type(leg1, pole)).
test(front_side, [nondet]) :-
    domus_model_vertex(bed, mattress, horizontal, _, _, P1), memberchk(front(short_side), P1),
    domus_model_vertex(couch, seat, horizontal, _, _, P2), memberchk(front(long_side), P2),
    domus_models_json(all, J), sub_string(J, _, _, _, "\"front\":\"short_side\"").
test(max_width, [nondet]) :-
    domus_model_vertex(couch, seat, horizontal, _, F, _), memberchk(max_width(1.0), F),
    domus_models_json(all, J), sub_string(J, _, _, _, "\"max_width\":1.0").
test(bad_max_width) :-
    good_text(T), replace(T, "area(0.1, 0.05)]", "area(0.1, 0.05), max_width(0)]", B),
    fault_of(B, bad_feature(top, max_width(0))).
test(max_width_not_on_main) :-
    good_text(T), replace(T, "area(0.02, 0.01)]", "area(0.02, 0.01), max_width(0.1)]", B),
    fault_of(B, max_width_not_main(leg1)).
test(bad_front_side) :-
    good_text(T), replace(T, "[faces(up)]", "[faces(up), front(wide)]", B),
    fault_of(B, bad_placement(top, front(wide))).
test(main_facing_a_side) :-
    good_text(T), replace(T, "[faces(up)]", "[faces(front)]", B),
    fault_of(B, main_faces_side(top, front)).
test(bad_relation) :-
    good_text(T), replace(T, "[relation(under)]", "[relation(raising)]", B),
    fault_of(B, bad_placement(leg1, relation(raising))).
test(missing_main) :-
    good_text(T), replace(T, "main(stool, top).", "", B),
    fault_of(B, missing_main).
test(main_not_vertex) :-
    good_text(T), replace(T, "main(stool, top)", "main(stool, seat)", B),
    fault_of(B, main_not_vertex(seat)).
test(edge_to_unknown_vertex) :-
    good_text(T), string_concat(T, "edge(stool, top, leg2).\n", B),
    fault_of(B, edge_to_unknown_vertex(top, leg2)).
test(asymmetric_opposites) :-
    good_text(T0),
    string_concat(T0, "vertex(stool, front, vertical, front, [height(0.3, 0.05), height_dev(0.1, 0.03), area(0.1, 0.05)], [faces(front), opposites([back])]).
vertex(stool, back, vertical, back, [height(0.3, 0.05), height_dev(0.1, 0.03), area(0.1, 0.05)], [faces(back)]).
edge(stool, top, front).
edge(stool, top, back).
", B),
    fault_of(B, asymmetric_opposites(front, back)).
test(weights_not_summing_to_one) :-
    good_text(T), string_concat(T, "weights(stool, full, [top-0.8, leg1-0.3]).\n", B),
    fault_of(B, weights_not_summing_to_one(full, S)),
    abs(S - 1.1) < 1e-9.
test(explicit_weights_used) :-
    domus_unload_model(stool),
    good_text(T), string_concat(T, "weights(stool, full, [top-0.75, leg1-0.25]).\n", B),
    write_model('w.pl', B, Path),
    domus_load_model_file(Path),
    domus_model_view(stool, full, [top, leg1], [0.75, 0.25]),
    domus_unload_model(stool).
test(missing_feature) :-
    good_text(T), replace(T, ", area(0.02, 0.01)", "", B),
    fault_of(B, missing_feature(leg1, area)).
test(negative_epsilon) :-
    good_text(T), replace(T, "height(0.6, 0.05)", "height(0.6, -0.05)", B),
    fault_of(B, bad_feature(top, height(0.6, -0.05))).
test(huge_height) :-                      % finite, but no measurement
    good_text(T), replace(T, "height(0.6, 0.05)", "height(1.0e29, 0.05)", B),
    fault_of(B, height_not_metres(top, 1.0e29)).
% Heights are metres above the floor (areas may be in other units): a height in cm, or below the
% floor, loaded and could never match anything.
test(height_in_centimetres) :-
    good_text(T), replace(T, "height(0.6, 0.05)", "height(60, 5)", B),
    fault_of(B, height_not_metres(top, 60)).
test(height_below_the_floor) :-
    good_text(T), replace(T, "height(0.6, 0.05)", "height(-0.6, 0.05)", B),
    fault_of(B, height_not_metres(top, -0.6)).
test(nan_height) :-
    good_text(T), replace(T, "height(0.6, 0.05)", "height(nan, 0.05)", B),
    fault_of(B, bad_feature(top, height(nan, 0.05))).
% A second horizontal vertex loads, with a warning: it is never matched.
test(second_horizontal_vertex_is_warned_about) :-
    good_text(T),
    string_concat(T, "vertex(stool, shelf, horizontal, shelf, [height(0.3, 0.05), height_dev(0.01, 0.01), area(0.1, 0.05)], []).\nedge(stool, top, shelf).\n", B),
    write_model('shelf.pl', B, Path),
    setup_call_cleanup(
        asserta((user:thread_message_hook(domus_model_warning(_, M, W), warning, _) :- assertz(seen_warning(M, W))), Ref),
        domus_load_model_file(Path),
        erase(Ref)),
    assertion(seen_warning(stool, second_horizontal(shelf))),
    assertion(domus_model_vertex(stool, shelf, horizontal, _, _, _)),
    domus_unload_model(stool).

% A model of another file with the name of a loaded one replaces it, with a warning naming both
% (a user's `chair` over the shipped one made the real chairs unknown without a word); loading
% the same file again says nothing.
test(replacing_a_model_of_another_file_is_warned_about) :-
    retractall(seen_warning(_, _)),
    good_text(T),
    write_model('stool_a.pl', T, A),
    write_model('stool_b.pl', T, B),
    setup_call_cleanup(
        asserta((user:thread_message_hook(domus_model_warning(_, M, W), warning, _) :- assertz(seen_warning(M, W))), Ref),
        ( domus_unload_model(stool),
          domus_load_model_file(A),
          domus_load_model_file(A),
          domus_load_model_file(B) ),
        erase(Ref)),
    absolute_file_name(A, AbsA),
    findall(M-W, seen_warning(M, W), Ws),
    assertion(Ws == [stool-replaces(AbsA)]),
    domus_unload_model(stool).

:- dynamic seen_warning/2.
test(no_model) :-
    fault_of("main(stool, top).\n", no_model).
test(unknown_fact) :-
    good_text(T), string_concat(T, "colour(stool, red).\n", B),
    fault_of(B, unknown_fact(colour(stool, red))).
test(unconnected_vertex) :-
    good_text(T), replace(T, "edge(stool, top, leg1).", "", B),
    fault_of(B, unconnected_vertex(leg1)).
% Unbound names are faults: memberchk/2 would bind them to the first vertex or view.
test(unbound_edge_end) :-
    good_text(T), string_concat(T, "edge(stool, leg1, _).\n", B),
    fault_of(B, edge_to_unknown_vertex(leg1, V)),
    assertion(var(V)).
test(unbound_main) :-
    good_text(T), replace(T, "main(stool, top).", "main(stool, _).", B),
    fault_of(B, main_not_vertex(V)),
    assertion(var(V)).
test(unbound_weights_view) :-
    good_text(T), string_concat(T, "weights(stool, _, [top-0.5, leg1-0.5]).\n", B),
    fault_of(B, unknown_view(V)),
    assertion(var(V)).
test(weights_given_twice) :-
    good_text(T),
    string_concat(T, "weights(stool, full, [top-0.5, leg1-0.5]).\nweights(stool, full, [top-0.6, leg1-0.4]).\n", B),
    fault_of(B, several_weights(full)).
test(misspelt_feature) :-
    good_text(T), replace(T, "[height(0.3, 0.05),", "[heigth(0.3, 0.05),", B),
    fault_of(B, unknown_feature(leg1, heigth(0.3, 0.05))).
test(model_name_a_variable) :-        % model(Stool, ...): a capitalised name is a variable
    good_text(T), replace(T, "model(stool,", "model(Stool,", B),
    write_model('varname.pl', B, Path),
    catch(domus_load_model_file(Path), error(domain_error(domus_model, model_fault(_, M, bad_model_name(N))), context(_, Msg)), true),
    assertion(M == '?'),
    assertion(var(N)),
    assertion(sub_string(Msg, _, _, _, "starting with a capital letter")).
test(unbound_feature) :-
    good_text(T), replace(T, "[height(0.3, 0.05),", "[height(0.3, 0.05), _,", B),
    fault_of(B, bad_feature(leg1, F)),
    assertion(var(F)).
test(derived_property_given) :-
    good_text(T), replace(T, "[kind(category)]", "[kind(category), vertices(99)]", B),
    fault_of(B, derived_property(vertices(99))).
test(bare_variable_term) :-
    good_text(T), string_concat(T, "_.\n", B),
    fault_of(B, unknown_fact(F)),
    assertion(var(F)).
test(not_half_loaded, [nondet]) :-
    % a sound stool is loaded; a bad file for the same model leaves it as it was
    good_text(T), write_model('stool.pl', T, P1), domus_load_model_file(P1),
    replace(T, "leg1, leg, leg", "leg1, pole, leg", B),
    write_model('stool2.pl', B, P2),
    catch(domus_load_model_file(P2), error(domain_error(domus_model, _), _), true),
    domus_model_property(stool, file(F)), sub_atom(F, _, _, 0, 'stool.pl'),
    aggregate_all(count, domus_model_vertex(stool, _, _, _, _, _), 2),
    domus_unload_model(stool).
test(message_names_file_model_fault, [nondet]) :-
    good_text(T), replace(T, "leg1, leg, leg", "leg1, pole, leg", B),
    write_model('msg.pl', B, Path),
    catch(domus_load_model_file(Path), E, true),
    message_to_codes(E, Codes),
    string_codes(S, Codes),
    sub_string(S, _, _, _, "stool"),
    sub_string(S, _, _, _, "msg.pl"),
    sub_string(S, _, _, _, "pole").
% Faults the fuzzing found loading silently (or, for the weights, as a bare float_overflow of
% is/2 naming neither the file nor the model).
test(unknown_kind) :-
    good_text(T), replace(T, "kind(category)", "kind(bogus)", B),
    fault_of(B, unknown_kind(bogus)).
test(several_kinds) :-
    good_text(T), replace(T, "kind(category)", "kind(category), kind(instance)", B),
    fault_of(B, several_kinds([category, instance])).
test(category_of_a_category_model) :-
    good_text(T), replace(T, "kind(category)", "kind(category), category(chair)", B),
    fault_of(B, category_not_instance(chair)).
test(category_not_an_atom) :-
    good_text(T), replace(T, "kind(category)", "kind(instance), category(\"chair\")", B),
    fault_of(B, bad_category("chair")).
test(category_is_itself) :-
    good_text(T), replace(T, "kind(category)", "kind(instance), category(stool)", B),
    fault_of(B, category_is_itself(stool)).
% An instance model may name a category that is not loaded (yet): instance models are loaded
% before their categories (alphabetical order) or without them (docs/learning.md section 5).
test(instance_of_a_category_not_loaded, [nondet]) :-
    domus_unload_model(stool),
    good_text(T), replace(T, "kind(category)", "kind(instance), category(nosuch)", B),
    write_model('inst.pl', B, Path),
    domus_load_model_file(Path),
    domus_model_property(stool, category(nosuch)),
    domus_unload_model(stool).
test(duplicate_feature, [nondet]) :-
    good_text(T), replace(T, "area(0.1, 0.05)]", "area(0.1, 0.05), area(5, 1)]", B),
    fault_of(B, duplicate_feature(top, area)),
    write_model('dup.pl', B, Path),
    catch(domus_load_model_file(Path), E, true),
    assertion(subsumes_term(error(domain_error(domus_model, model_fault(_, stool, _)), _), E)),
    message_to_codes(E, Codes), string_codes(S, Codes),
    assertion(sub_string(S, _, _, _, "stool")),
    assertion(sub_string(S, _, _, _, "dup.pl")),
    assertion(sub_string(S, _, _, _, "area twice")).
test(duplicate_placement) :-
    good_text(T), replace(T, "[faces(up)]", "[faces(up), faces(any)]", B),
    fault_of(B, duplicate_placement(top, faces)).
test(weights_overflowing, [nondet]) :-
    good_text(T), string_concat(T, "weights(stool, full, [top-1e308, leg1-1e308]).\n", B),
    fault_of(B, bad_weights(full, Ws)),
    assertion(Ws == [top-1.0e308, leg1-1.0e308]).
test(weight_above_one) :-            % the sum, 1.004, is within the tolerance
    good_text(T), string_concat(T, "weights(stool, full, [top-1.004, leg1-0]).\n", B),
    fault_of(B, bad_weights(full, _)).
test(new_faults_keep_the_loaded_model, [nondet]) :-
    good_text(T), write_model('stool.pl', T, P1), domus_load_model_file(P1),
    string_concat(T, "weights(stool, full, [top-1e308, leg1-1e308]).\n", B1),
    write_model('stool_w.pl', B1, P2),
    catch(domus_load_model_file(P2), error(domain_error(domus_model, _), _), true),
    replace(T, "kind(category)", "kind(bogus)", B2),
    write_model('stool_k.pl', B2, P3),
    catch(domus_load_model_file(P3), error(domain_error(domus_model, _), _), true),
    domus_model_property(stool, file(F)), sub_atom(F, _, _, 0, 'stool.pl'),
    domus_model_property(stool, kind(category)),
    \+ domus_model_weights(stool, _, _),
    domus_unload_model(stool).
test(syntax_error, [throws(error(syntax_error(_), _))]) :-
    write_model('syn.pl', "model(stool, [kind(category)]\n", Path),
    domus_load_model_file(Path).
test(missing_file, [throws(error(existence_error(file, _), _))]) :-
    domus_load_model_file('/no/such/model.pl').
% A path that exists but is no regular file: was "no such model file".
test(model_file_is_a_device, [throws(error(permission_error(open, source_sink, '/dev/zero'),
                                           context(domus_load_model_file/1, _)))]) :-
    domus_load_model_file('/dev/zero').
test(model_file_is_a_directory, [throws(error(permission_error(open, source_sink, Dir), _))]) :-
    tmp_path('dir.pl', Dir),
    (   exists_directory(Dir) -> true ; make_directory(Dir) ),
    domus_load_model_file(Dir).
test(instance_model, [nondet]) :-
    domus_instance_model(chair, my_chair, [seat-[height(0.47), area(0.20)]], []),
    domus_model_property(my_chair, kind(instance)),
    domus_model_vertex(my_chair, seat, horizontal, seat, F, _),
    memberchk(height(0.47, E), F), abs(E - 0.02) < 1e-9,      % a learned model's floors:
    memberchk(area(0.2, EA), F), abs(EA - 0.03) < 1e-9,       % tighter than chair's 0.04, 0.10
    memberchk(height_dev(0.01, 0.01), F),                     % not measured: the category's
    tmp_path('my_chair.pl', Out),
    domus_write_model(my_chair, Out),
    domus_unload_model(my_chair),
    domus_load_model_file(Out),
    domus_model_vertex(my_chair, seat, _, _, F2, _), F2 == F,
    % a new version of it replaces the file; another model does not, nor does it replace a
    % file that is no model file
    domus_instance_model(chair, my_chair, [seat-[height(0.48)]], [tolerance(0.1), file(Out)]),
    absolute_file_name(Out, AbsOut),
    assertion(domus_model_property(my_chair, file(AbsOut))),   % where it is now
    domus_unload_model(my_chair),
    domus_load_model_file(Out),
    domus_model_vertex(my_chair, seat, _, _, F3, _),
    assertion(memberchk(height(0.48, 0.048), F3)),
    size_file(Out, Size),
    catch(domus_instance_model(chair, other_chair, [], [file(Out)]), E1, true),
    assertion(subsumes_term(error(permission_error(replace, model_file, _), context(domus_instance_model/4, _)), E1)),
    assertion(\+ domus_model(other_chair)),
    assertion(size_file(Out, Size)),
    tmp_path('notes.txt', Notes),
    setup_call_cleanup(open(Notes, write, S), format(S, "my notes~n", []), close(S)),
    catch(domus_write_model(my_chair, Notes), E2, true),
    assertion(subsumes_term(error(permission_error(replace, model_file, _), context(domus_write_model/2, _)), E2)),
    read_file_to_string(Notes, Text, []), assertion(Text == "my notes\n"),
    % an empty file (made by touch, mktemp) takes any model; so does a file of the same model
    % with a syntax error further on (a broken version of it)
    tmp_path('empty.pl', Empty),
    setup_call_cleanup(open(Empty, write, S0), true, close(S0)),
    domus_write_model(my_chair, Empty),
    assertion(( read_file_to_terms(Empty, Ts, []), memberchk(model(my_chair, _), Ts) )),
    tmp_path('broken.pl', Broken),
    setup_call_cleanup(open(Broken, write, S1), format(S1, "model(my_chair, []).~nvertex(my_chair, (.~n", []), close(S1)),
    domus_write_model(my_chair, Broken),
    catch(domus_write_model(my_chair, '/dev/null'), E3, true),           % a device: refused
    assertion(subsumes_term(error(permission_error(open, source_sink, '/dev/null'), _), E3)),
    assertion(( read_file_to_terms(Broken, Ts2, []), memberchk(main(my_chair, seat), Ts2) )),
    domus_unload_model(my_chair).
% Everything is checked before the instance is stored: nothing is stored after an error, and a
% category model is never replaced.
test(instance_model_errors) :-
    Caught = [E1, E2, E3, E4, E5, E6, E7, E8, E9],
    catch(domus_instance_model(chair, dining_table, [], []), E1, true),
    catch(domus_instance_model(chair, n1, [nosuchvertex-[height(0.5)]], []), E2, true),
    catch(domus_instance_model(chair, n1, [seat-[height(a)]], []), E3, true),
    catch(domus_instance_model(chair, n1, [seat-[area(-1.0)]], []), E4, true),
    catch(domus_instance_model(chair, n1, [seat-[height(46)]], []), E4b, true),   % in cm
    assertion(subsumes_term(error(domain_error(height, 46), context(domus_instance_model/4, _)), E4b)),
    catch(domus_instance_model(chair, n1, [seat-foo], []), E5, true),
    catch(domus_instance_model(chair, n1, [], [tolerance(a)]), E6, true),
    catch(domus_instance_model(chair, n1, [], [file('/nonexistent_dir/n1.pl')]), E7, true),
    catch(domus_instance_model(chair, n1, [seat-[height(0.5)], seat-[height(0.9)]], []), E8, true),
    catch(domus_instance_model(chair, n1, [seat-[height(0.5), height(0.9)]], []), E9, true),
    assertion(Caught = [ error(permission_error(replace, category_model, dining_table), _),
                         error(existence_error(model_vertex, nosuchvertex), _),
                         error(type_error(number, a), _),
                         error(domain_error(area, -1.0), _),
                         error(type_error(list, foo), _),
                         error(type_error(number, a), _),
                         error(existence_error(directory, '/nonexistent_dir'), _),
                         error(domain_error(measured_once, seat), _),
                         error(domain_error(measured_once, seat-height), _) ]),
    assertion(\+ domus_model(n1)),
    assertion(domus_model_property(dining_table, kind(category))).
% A model whose areas are all 0 has equal weights in its views (the weights were left unbound:
% the JSON export looped for ever and every recognition failed).
test(views_of_a_model_without_area) :-
    write_model('area0.pl', "model(zz_area0, [kind(category)]).\nmain(zz_area0, top).\nvertex(zz_area0, top, horizontal, top, [height(0.7,0.1), height_dev(0.01,0.01), area(0,0)], [faces(up)]).\n", Path),
    domus_load_model_file(Path),
    domus_model_views(zz_area0, Views),
    domus_unload_model(zz_area0),
    assertion(Views == [view(full, [top], [1.0])]).
% A directory with a good and a bad model file loads neither.
test(bad_file_loads_none_of_its_directory) :-
    tmp_path(mdir, Dir),
    (   exists_directory(Dir) -> true ; make_directory(Dir) ),
    good_text(T),
    replace(T, "stool", "zz_ok", T1), replace(T1, "stool", "zz_ok", T2), replace(T2, "stool", "zz_ok", T3),
    replace(T3, "stool", "zz_ok", T4), replace(T4, "stool", "zz_ok", Good),
    directory_file_path(Dir, 'a_ok.pl', A),
    setup_call_cleanup(open(A, write, S1), write(S1, Good), close(S1)),
    directory_file_path(Dir, 'b_bad.pl', B),
    setup_call_cleanup(open(B, write, S2), write(S2, "main(zz_bad, top).\n"), close(S2)),
    catch(domus_load_models(Dir), E, true),
    assertion(subsumes_term(error(domain_error(domus_model, model_fault(_, _, _)), _), E)),
    assertion(\+ domus_model(zz_ok)),
    domus_load_model_file(A),                % the good file alone loads
    assertion(domus_model(zz_ok)),
    domus_unload_model(zz_ok).
% Two files of one directory defining the same model: an error, not the later one winning.
test(model_defined_in_two_files_of_a_directory) :-
    tmp_path(mdir2, Dir),
    (   exists_directory(Dir) -> true ; make_directory(Dir) ),
    good_text(T),
    forall(member(F, ['a.pl', 'b.pl']),
           ( directory_file_path(Dir, F, P),
             setup_call_cleanup(open(P, write, S), write(S, T), close(S)) )),
    domus_unload_model(stool),
    catch(domus_load_models(Dir), E, true),
    assertion(subsumes_term(error(domain_error(domus_model,
                                               model_fault(_, stool, defined_in_two_files(_))), _), E)),
    E = error(domain_error(_, model_fault(F2, _, defined_in_two_files(F1))), _),
    assertion(sub_atom(F1, _, _, 0, 'a.pl')),
    assertion(sub_atom(F2, _, _, 0, 'b.pl')),
    assertion(\+ domus_model(stool)).
test(json_export, [nondet]) :-
    domus_models_json([chest_of_drawers], J),
    sub_string(J, _, _, _, "\"front_left\""),
    sub_string(J, _, _, _, "\"chest_of_drawers\"").

message_to_codes(E, Codes) :-
    message_to_codes(E, [], Codes0), !, Codes = Codes0.
message_to_codes(E, _, Codes) :-
    '$messages':translate_message(E, Lines, []),
    with_output_to(codes(Codes), print_message_lines(current_output, '', Lines)).

:- end_tests(domus_models).
