/*  Tests of the ontology and the knowledge-base settings (prolog/domus_kb.pl,
    ontology/domus.ttl).

    Run:  DOMUS_LIB_DIR=build/lib scripts/run-plunit tests/prolog/test_kb.plt
*/
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(semweb/rdf11)).
:- prolog_load_context(directory, Dir),
   file_directory_name(Dir, Tests),
   file_directory_name(Tests, Root),
   atomic_list_concat([Root, prolog], /, Lib),
   (   user:file_search_path(library, Lib) -> true
   ;   asserta(user:file_search_path(library, Lib))
   ).
:- use_module(library(domus_kb)).

:- begin_tests(ontology).

test(the_six_and_their_parents) :-
    forall(member(C-P, [dining_table-table, centre_table-table, chair-seating, couch-seating,
                        bed-bed_furniture, chest_of_drawers-storage_furniture]),
           ( assertion(kb_furniture_class(C)), assertion(kb_is_a(C, P)),
             assertion(kb_is_a(C, furniture)) )).

test(is_a_is_not_symmetric_or_loose) :-
    assertion(kb_is_a(centre_table, table)),
    assertion(\+ kb_is_a(table, centre_table)),
    assertion(\+ kb_is_a(chair, table)),
    assertion(\+ kb_is_a(bed, seating)).

% both classes unbound: an instantiation error whose message says what to bind
test(is_a_needs_one_class) :-
    catch(kb_is_a(_, _), error(E, context(PI, Msg)), true),
    assertion(E == instantiation_error),
    assertion(PI == kb_is_a/2),
    assertion(sub_string(Msg, _, _, _, "bind Class or Super")).

test(affordances_come_from_main_part_roles) :-
    findall(C, kb_class_affords(C, sitting), Sit), msort(Sit, S1),
    assertion(S1 == [bed, chair, couch]),
    findall(C, kb_class_affords(C, lying), Lie),
    assertion(Lie == [bed]),
    findall(C, kb_class_affords(C, supporting), Sup), msort(Sup, S2),
    assertion(S2 == [centre_table, chest_of_drawers, dining_table, table]),
    assertion(kb_class_affords(couch, sitting, role(cushion))).

test(soft_parts) :-
    findall(R, kb_soft_role(R), Rs), msort(Rs, S),
    assertion(S == [cushion, mattress]),
    assertion(kb_main_role(bed, mattress)),
    assertion(kb_main_role(chest_of_drawers, top)).

test(component_classes) :-
    findall(T-C, kb_component_class(T, C), L), msort(L, S),
    assertion(S == [horizontal-horizontal_plane, leg-leg, vertical-vertical_plane]).

test(knowrob_and_soma_names) :-
    rdf_global_id(soma:'Table', SomaTable),
    assertion(kb_external_class(table, SomaTable)),
    rdf_global_id(knowrob:'Table-PieceOfFurniture', KrTable),
    assertion(kb_external_class(table, KrTable)),
    rdf_global_id(knowrob:'SupportingPlane', KrSP),
    assertion(kb_external_class(supporting, KrSP)).

test(affordance_classes) :-
    findall(A, kb_affordance(A), As), msort(As, S),
    assertion(S == [lying, sitting, supporting]).

% A class that is not an atom is a type error of the predicate asked (it came from
% atom_concat/3 inside rdf_global_id/2, or was an instantiation_error).
test(class_not_an_atom) :-
    forall(member(G, [kb_furniture_class(f(x)), kb_is_a(123, _), kb_external_class(f(x), _)]),
           (   catch(G, E, true),
               functor(G, N, A),
               assertion(subsumes_term(error(type_error(atom, _), context(N/A, _)), E))
           )).

test(missing_ontology_file, [error(existence_error(file, 'no/such.ttl'))]) :-
    kb_load_ontology('no/such.ttl').

% A file with a syntax error adds nothing (semweb printed the error and loaded the triples
% before it); a valid RDF/XML file loads; a file of another kind is refused.
test(ontology_syntax_errors) :-
    tmp_file(onto, Base),
    file_name_extension(Base, ttl, Ttl),
    setup_call_cleanup(open(Ttl, write, S1),
                       format(S1, "@prefix ex: <http://example.org/zz#> .~nex:a ex:b ex:c .~nex:d ex:e~nex:f ex:g .~n", []),
                       close(S1)),
    catch(kb_load_ontology(Ttl), E1, true),
    assertion(subsumes_term(error(syntax_error(_), context(kb_load_ontology/1, _)), E1)),
    assertion(\+ rdf(_, 'http://example.org/zz#b', _)),
    kb_ontology_loaded(Files),
    assertion(\+ memberchk(Ttl, Files)),
    file_name_extension(Base, owl, Owl),
    setup_call_cleanup(open(Owl, write, S2),
                       format(S2, "<rdf:RDF xmlns:rdf=\"http://www.w3.org/1999/02/22-rdf-syntax-ns#\" xmlns:ex=\"http://example.org/zz#\"><rdf:Description rdf:about=\"http://example.org/zz#x\"><ex:p rdf:resource=\"http://example.org/zz#y\"/></rdf:Description></rdf:RDF>~n", []),
                       close(S2)),
    kb_load_ontology(Owl),
    assertion(rdf('http://example.org/zz#x', 'http://example.org/zz#p', 'http://example.org/zz#y')),
    rdf_unload(Owl),
    file_name_extension(Base, pl, Pl),
    setup_call_cleanup(open(Pl, write, S3), format(S3, "a.~n", []), close(S3)),
    catch(kb_load_ontology(Pl), E3, true),
    assertion(subsumes_term(error(domain_error(ontology_file, Pl), _), E3)),
    % an undeclared prefix is a syntax error naming the file (it was an existence_error whose
    % context was a closed stream); well-formed XML that is no RDF too (it loaded nothing
    % and was listed as loaded)
    atom_concat(Base, '_nopfx', Base2), file_name_extension(Base2, ttl, Ttl2),
    setup_call_cleanup(open(Ttl2, write, S4), format(S4, "zz:a zz:b zz:c .~n", []), close(S4)),
    catch(kb_load_ontology(Ttl2), E4, true),
    assertion(subsumes_term(error(syntax_error(undeclared_prefix(zz)), context(kb_load_ontology/1, _)), E4)),
    atom_concat(Base, '_notrdf', Base3), file_name_extension(Base3, rdf, Rdf),
    setup_call_cleanup(open(Rdf, write, S5), format(S5, "<foo><bar>x</bar></foo>~n", []), close(S5)),
    catch(kb_load_ontology(Rdf), E5, true),
    assertion(subsumes_term(error(syntax_error(not_rdf_xml), context(kb_load_ontology/1, _)), E5)),
    kb_ontology_loaded(Files2),
    assertion(\+ memberchk(Ttl2, Files2)),
    assertion(\+ memberchk(Rdf, Files2)),
    maplist(delete_file, [Ttl, Owl, Pl, Ttl2, Rdf]).

test(class_arguments_checked) :-
    catch(kb_known_class(_), E1, true),
    assertion(subsumes_term(error(instantiation_error, context(kb_known_class/1, _)), E1)),
    catch(kb_known_class(42), E2, true),
    assertion(subsumes_term(error(type_error(atom, 42), context(kb_known_class/1, _)), E2)),
    catch(kb_class_iri(_, _), E3, true),
    assertion(subsumes_term(error(instantiation_error, context(kb_class_iri/2, _)), E3)),
    catch(kb_main_role(42, _), E4, true),
    assertion(subsumes_term(error(type_error(atom, 42), context(kb_main_role/2, _)), E4)),
    catch(kb_class_affords(42, _), E5, true),
    assertion(subsumes_term(error(type_error(atom, 42), context(kb_class_affords/2, _)), E5)),
    assertion(kb_known_class(chair)),
    assertion(\+ kb_known_class(no_such_class)),
    assertion(kb_main_role(dining_table, top)).

:- end_tests(ontology).

:- begin_tests(footprints_and_settings, [cleanup(kb_reset_settings)]).

test(footprints) :-
    forall(member(O, [glass, cup, plate, book, laptop]), assertion(object_footprint(O, _))),
    object_radius(glass, R), assertion(abs(R - 0.04) < 1e-12),
    object_radius(laptop, RL), assertion(abs(RL - sqrt(0.34**2 + 0.24**2)/2) < 1e-12).

test(footprints_are_extensible, [cleanup(retractall(domus_kb:footprint(vase, _)))]) :-
    assertz(domus_kb:footprint(vase, circle(0.15))),
    object_radius(vase, R), assertion(abs(R - 0.075) < 1e-12).

test(unknown_object, [error(existence_error(object_footprint, piano))]) :-
    object_radius(piano, _).

test(settings) :-
    kb_setting(max_tilt_deg, T), assertion(T =:= 10),
    kb_set_setting(gate, 0.8), kb_setting(gate, G), assertion(G =:= 0.8),
    kb_reset_settings, kb_setting(gate, G0), assertion(G0 =:= 0.5),
    catch(kb_set_setting(gate, -1), E1, true),
    assertion(E1 = error(domain_error(gate, -1), _)),
    catch(kb_set_setting(colour, 1), E2, true),
    assertion(E2 = error(domain_error(kb_setting, colour), _)),
    catch(kb_set_setting(missing_after, 1.5), E3, true),
    assertion(E3 = error(type_error(integer, 1.5), _)),
    kb_setting(unrecognised, U), assertion(U == false),
    kb_check_setting(gate, 2.0), kb_setting(gate, G1), assertion(G1 =:= 0.5),   % checks only
    catch(kb_check_setting(reach_max, 9), E4, true),
    assertion(E4 = error(domain_error(reach_max, 9), _)),
    catch(kb_check_setting(unrecognised, maybe), E5, true),
    assertion(E5 = error(type_error(boolean, maybe), _)).

% A footprint added with a negative or non-numeric size is an error naming the object and
% its shape (it reached the free-spot search, which named a surface).
test(bad_footprint, [cleanup(retractall(domus_kb:footprint(zz_neg, _)))]) :-
    assertz(domus_kb:footprint(zz_neg, circle(-1))),
    catch(object_radius(zz_neg, _), E, true),
    assertion(subsumes_term(error(domain_error(object_footprint, zz_neg-circle(-1)), _), E)),
    % sizes up to 20 m, as documented (box(15, 15) was refused: its radius is over 10 m)
    retractall(domus_kb:footprint(zz_neg, _)),
    assertz(domus_kb:footprint(zz_neg, box(15, 15))),
    object_radius(zz_neg, R),
    assertion(abs(R - sqrt(450)/2) < 1e-12),
    assertz(domus_kb:footprint(zz_big, box(21, 1))),
    catch(object_radius(zz_big, _), E2, true),
    retractall(domus_kb:footprint(zz_big, _)),
    assertion(subsumes_term(error(domain_error(object_footprint, zz_big-box(21, 1)), _), E2)).

% NaN is out of every range (it was an arithmetic evaluation_error); a bound is kept on its
% side of its partner (clutter_min 0.9 above clutter_max 0.3 made every perceive_cloud fail).
test(settings_nan_and_order, [cleanup(kb_reset_settings)]) :-
    NaN is nan,
    catch(kb_set_setting(gate, NaN), E1, true),
    assertion(subsumes_term(error(domain_error(gate, _), context(kb_set_setting/2, _)), E1)),
    catch(kb_check_setting(max_tilt_deg, NaN), E2, true),
    assertion(subsumes_term(error(domain_error(max_tilt_deg, _), context(kb_check_setting/2, _)), E2)),
    catch(kb_set_setting(clutter_min, 0.9), E3, true),
    assertion(E3 = error(domain_error(clutter_min, 0.9), _)),
    kb_setting(clutter_min, Min), assertion(Min =:= 0.01),
    catch(kb_set_setting(remove_after, 1), E4, true),
    assertion(E4 = error(domain_error(remove_after, 1), _)),
    kb_set_setting(clutter_max, 1.5), kb_set_setting(clutter_min, 0.9),   % the partner first
    kb_setting(clutter_min, Min2), assertion(Min2 =:= 0.9),
    kb_set_setting(missing_after, 4),                                     % equal is allowed
    kb_setting(missing_after, MA), assertion(MA == 4).

:- end_tests(footprints_and_settings).
