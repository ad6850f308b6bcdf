/*  Tests of library(domus_views): partial views and their weights (core paper §3.3, §4.3,
    §5.3), reproducing Table 2 (chest of drawers) and Table 3 (dining table) from the areas
    given there.  Run: scripts/run-plunit tests/prolog/test_views.plt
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

write_model(Name, Text, Path) :-
    tmp_file(Name, Path),
    setup_call_cleanup(open(Path, write, S), write(S, Text), close(S)).

% The chest of drawers of Table 2: areas in the paper's units (cm^2).
table2_model("model(paper_chest, [kind(instance)]).
main(paper_chest, top).
vertex(paper_chest, side_l, vertical, side, [height(0.4, 0.1), height_dev(0.2, 0.1), area(1575.5, 100)], [at(left), faces(left), relation(below), opposites([side_r])]).
vertex(paper_chest, front, vertical, front, [height(0.4, 0.1), height_dev(0.2, 0.1), area(9155.5, 100)], [at(front), faces(front), relation(below), opposites([back])]).
vertex(paper_chest, side_r, vertical, side, [height(0.4, 0.1), height_dev(0.2, 0.1), area(1575.5, 100)], [at(right), faces(right), relation(below), opposites([side_l])]).
vertex(paper_chest, back, vertical, back, [height(0.4, 0.1), height_dev(0.2, 0.1), area(9155.5, 100)], [at(back), faces(back), relation(below), opposites([front])]).
vertex(paper_chest, top, horizontal, top, [height(0.8, 0.1), height_dev(0.01, 0.01), area(1914, 100)], [faces(up)]).
edge(paper_chest, top, side_l).
edge(paper_chest, top, front).
edge(paper_chest, top, side_r).
edge(paper_chest, top, back).
").

% The dining table of Table 3.
table3_model("model(paper_table, [kind(instance)]).
main(paper_table, top).
vertex(paper_table, top, horizontal, top, [height(0.75, 0.05), height_dev(0.01, 0.01), area(8159, 100)], [faces(up)]).
vertex(paper_table, l1, leg, leg, [height(0.4, 0.1), height_dev(0.2, 0.1), area(947, 100)], []).
vertex(paper_table, l2, leg, leg, [height(0.4, 0.1), height_dev(0.2, 0.1), area(947, 100)], []).
vertex(paper_table, l3, leg, leg, [height(0.4, 0.1), height_dev(0.2, 0.1), area(947, 100)], []).
vertex(paper_table, l4, leg, leg, [height(0.4, 0.1), height_dev(0.2, 0.1), area(947, 100)], []).
edge(paper_table, top, l1).
edge(paper_table, top, l2).
edge(paper_table, top, l3).
edge(paper_table, top, l4).
").

% (each test writes its model to a fresh file: the one loaded before is unloaded first, so
% that the loader has no other file's model to warn about replacing)
load_text(Name, Text) :-
    write_model(Name, Text, Path),
    forall(member(M, [paper_chest, paper_table]), domus_unload_model(M)),
    domus_load_model_file(Path).

% percent(+Weights, -Percent)
percent(Ws, Ps) :- maplist([W, P]>>(P is W * 100), Ws, Ps).

% The paper's printed percentages agree with the exact shares of its areas to within Tol
% percentage points (it truncates some and rounds others; see docs/models.md).
close_to(Tol, Expected, Actual) :- abs(Expected - Actual) =< Tol.

:- begin_tests(domus_views).

test(table2_full_model, [nondet]) :-
    table2_model(T), load_text(t2, T),
    domus_model_view(paper_chest, full, Vs, Ws),
    Vs == [side_l, front, side_r, back, top],
    percent(Ws, Ps),
    maplist(close_to(0.011), [6.74, 39.16, 6.74, 39.16, 8.19], Ps),
    sum_list(Ws, S), abs(S - 1) < 1e-12,
    nth1(2, Ws, WF), abs(WF - 9155.5 / 23376) < 1e-12.

test(table2_front_views, [nondet]) :-
    table2_model(T), load_text(t2, T),
    domus_model_view(paper_chest, front_left, VL, WL),
    VL == [side_l, front, top],
    percent(WL, PL),
    maplist(close_to(0.011), [12.45, 72.41, 15.13], PL),
    domus_model_view(paper_chest, front_right, VR, WR),
    VR == [front, side_r, top],
    percent(WR, PR),
    maplist(close_to(0.011), [72.41, 12.45, 15.13], PR).

test(table2_no_view_shows_opposites) :-
    table2_model(T), load_text(t2, T),
    domus_model_views(paper_chest, Views),
    findall(V, member(view(V, _, _), Views), Names),
    Names == [full, front_left, front_right, back_left, back_right],
    forall(( member(view(V, Vs, _), Views), V \== full ),
           \+ ( memberchk(front, Vs), memberchk(back, Vs) )),
    domus_unload_model(paper_chest).

test(table3_dining_table_only_full) :-
    table3_model(T), load_text(t3, T),
    domus_model_views(paper_table, Views),
    Views = [view(full, [top, l1, l2, l3, l4], Ws)],
    percent(Ws, Ps),
    maplist(close_to(0.025), [68.31, 7.92, 7.92, 7.92, 7.92], Ps),
    domus_unload_model(paper_table).

test(shipped_models_views, [nondet]) :-
    domus_model_property(dining_table, views([full])),
    domus_model_property(centre_table, views([full])),
    domus_model_property(chair, views([full])),
    domus_model_property(chest_of_drawers, views([full, front_left, front_right, back_left, back_right])),
    domus_model_view(couch, back_left, Vs, _),
    \+ memberchk(backrest, Vs), \+ memberchk(front, Vs), memberchk(rear, Vs).

test(view_weights_sum_to_one) :-
    forall(domus_model_view(_, _, _, Ws),
           ( sum_list(Ws, S), abs(S - 1) < 1e-9 )).

% Weights are floats, as documented, whether shares of integer areas or written in the file as
% integers or rationals (they came back as 1 and 1r2).
test(weights_are_floats) :-
    load_text(zz_w1, "model(zz_w1, []).\nmain(zz_w1, top).\nvertex(zz_w1, top, horizontal, top, [height(0.7, 0.1), height_dev(0.01, 0.01), area(1, 1)], [faces(up)]).\n"),
    domus_model_views(zz_w1, V1),
    domus_unload_model(zz_w1),
    assertion(V1 == [view(full, [top], [1.0])]),
    load_text(zz_w2, "model(zz_w2, []).\nmain(zz_w2, top).\nvertex(zz_w2, top, horizontal, top, [height(0.7, 0.1), height_dev(0.01, 0.01), area(1, 1)], [faces(up)]).\nvertex(zz_w2, l1, leg, leg, [height(0.3, 0.1), height_dev(0.1, 0.1), area(1, 1)], []).\nedge(zz_w2, top, l1).\nweights(zz_w2, full, [top-1r2, l1-1r2]).\n"),
    domus_model_views(zz_w2, V2),
    domus_unload_model(zz_w2),
    assertion(V2 == [view(full, [top, l1], [0.5, 0.5])]).

:- end_tests(domus_views).
