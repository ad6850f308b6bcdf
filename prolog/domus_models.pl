:- module(domus_models,
          [ domus_load_models/1,          % +Dir
            domus_load_model_file/1,      % +File
            domus_unload_model/1,         % +Name
            domus_model/1,                % ?Name
            domus_model_property/2,       % ?Name, ?Property
            domus_model_vertex/6,         % ?Name, ?Vertex, ?Type, ?Role, ?Features, ?Placement
            domus_model_main/2,           % ?Name, ?Vertex
            domus_model_edge/3,           % ?Name, ?A, ?B
            domus_model_weights/3,        % ?Name, ?View, ?Weights
            domus_model_term/2,           % +Name, -Term
            domus_models_dir/1,           % -Dir
            domus_models_json/2,          % +Names, -JSON
            export_json/1,                % +File
            domus_instance_model/4,       % +Category, +Name, +Measured, +Options
            domus_write_model/2           % +Name, +File
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).
:- use_module(library(readutil)).
:- use_module(library(http/json)).
:- use_module(domus_views).

/** <module> Furniture graph models: loading, checking, listing

A furniture model is a graph (core paper §3.1): its vertices are geometric
components (horizontal plane, vertical plane, leg) with features and their
uncertainty epsilon (§3.4, §5.2), one vertex is the main node (the horizontal
plane most used by people), edges join adjacent components, and every vertex
says which side of the piece it faces and which vertices are opposite to it
(§4.3; the earlier paper's §3.4), from which the partial views are derived
(library(domus_views)).

A model is one Prolog file of plain facts (no module header), see
docs/models.md and models/README.md for the format:

```
model(chair, [kind(category), description("...")]).
main(chair, seat).
vertex(chair, seat, horizontal, seat,
       [height(0.46, 0.04), height_dev(0.010, 0.010), area(0.18, 0.10)],
       [faces(up)]).
vertex(chair, backrest, vertical, backrest, [...], [at(back), faces(any), relation(above)]).
edge(chair, seat, backrest).
```

Files are READ (read_term/3), never consulted: a model file cannot run code.
All facts of a file are checked before any is stored, so a bad model is never
half-loaded; the error is

```
error(domain_error(domus_model, model_fault(File, Model, Fault)),
      context(Predicate, Message))
```

with Fault a term naming the problem (e.g. `unknown_type(seat, horizonal)`)
and Message a string saying the same in words; print_message/2 prints it as
"domus model <Model> in <File>: <Message>".

The models of the repository's models/ directory are loaded when this module
is loaded (when the directory exists).
*/

:- dynamic
    m_model/3,          % Name, Props, File
    m_main/2,           % Name, Vertex
    m_vertex/6,         % Name, Vertex, Type, Role, Features, Placement
    m_edge/3,           % Name, A, B
    m_weights/3.        % Name, View, [Vertex-Weight]

:- dynamic models_root/1.
:- prolog_load_context(directory, Dir),
   file_directory_name(Dir, Root),
   retractall(models_root(_)),
   assertz(models_root(Root)).

%!  domus_models_dir(-Dir) is det.
%
%   Dir is the repository's models/ directory (next to prolog/), the default
%   model directory, loaded when this module is loaded.

domus_models_dir(Dir) :-
    models_root(Root),
    atomic_list_concat([Root, models], /, Dir).

                 /*******************************
                 *           LOADING            *
                 *******************************/

%!  domus_load_models(+Dir) is det.
%
%   Loads every `*.pl` file of directory Dir with domus_load_model_file/1,
%   in alphabetical order.  A model with the name of one already loaded
%   replaces it.
%
%   @error existence_error(directory, Dir) if Dir is not a directory.
%   @error domain_error(domus_model, model_fault(File, Model, Fault)) for the
%   first bad file (and the errors of domus_load_model_file/1), or
%   model_fault(File2, Model, defined_in_two_files(File1)) when two of its
%   files define the same model: every file
%   is checked before any is stored, so then none of the directory's models
%   is loaded and those loaded before stay as they were.

domus_load_models(Dir) :-
    must_be(text, Dir),
    (   exists_directory(Dir)
    ->  true
    ;   (   access_file(Dir, exist)
        ->  format(string(Msg), "~w is a file, not a directory of models: \c
                                 domus_load_model_file/1 loads one model file", [Dir])
        ;   format(string(Msg), "no such model directory: ~w", [Dir])
        ),
        throw(error(existence_error(directory, Dir), context(domus_load_models/1, Msg)))
    ),
    directory_files(Dir, Entries0),
    msort(Entries0, Entries),
    findall(File-Model,
            ( member(E, Entries),
              file_name_extension(_, pl, E),
              \+ sub_atom(E, 0, _, _, '.'),
              directory_file_path(Dir, E, File),
              exists_file(File),
              checked_model_file(File, domus_load_models/1, Model)
            ),
            Checked),
    (   append(_, [F1-model(N, _, _, _, _, _)|Later], Checked),
        memberchk(F2-model(N, _, _, _, _, _), Later)
    ->  fault(F2, N, defined_in_two_files(F1), domus_load_models/1)  % the later would win
    ;   true
    ),
    forall(member(File-Model, Checked), store_loaded_model(Model, File)).

% store_loaded_model(+Model, +File): stores Model of File, with a warning when it replaces a
% model of the same name from another file (a user's `chair` over the shipped one made the real
% chairs unknown without a word).
store_loaded_model(Model, File) :-
    Model = model(Name, _, _, _, _, _),
    (   m_model(Name, _, Old), Old \== File
    ->  print_message(warning, domus_model_warning(File, Name, replaces(Old)))
    ;   true
    ),
    store_model(Model, File).

%!  domus_load_model_file(+File) is det.
%
%   Reads and checks the model in File (exactly one model per file) and, when
%   it is sound, stores it, replacing a model of the same name.
%
%   @error existence_error(file, File) if File does not exist.
%   @error permission_error(open, source_sink, File) if File exists but is
%   not a regular file (a directory, a device such as /dev/zero).
%   @error syntax_error(...) when File is not valid Prolog text.
%   @error domain_error(domus_model, model_fault(File, Model, Fault)) when
%   the model is not sound; nothing of it is stored.  Faults:
%     - no_model, several_models(Names): not exactly one model/2 fact;
%     - unknown_fact(Term): a term that is not a model fact;
%     - other_model(Term): a fact about another model than the file's;
%     - bad_model_name(N), bad_model_properties(P): model/2 with a name that
%       is not an atom or properties that are not a list;
%     - derived_property(P): model/2 giving file(_), main(_), vertices(_),
%       edges(_) or views(_), which domus_model_property/2 derives;
%     - unknown_kind(K), several_kinds(Ks): a kind other than `category`
%       or `instance`, or more than one kind(_) (a model may give none);
%     - bad_category(C), several_categories(Cs), category_not_instance(C),
%       category_is_itself(C): category(C) with C not an atom, given twice,
%       in a model that is not kind(instance), or naming the model itself.
%       The category need not be loaded (it may be loaded later, or not at
%       all: docs/learning.md);
%     - missing_main, several_mains(Vs), main_not_vertex(V) (also an unbound V),
%       main_not_horizontal(V), main_faces_side(V, Side) (every view shows
%       the main node: it faces up or any), max_width_not_main(V) (only the
%       main node may bound its width);
%     - bad_vertex_name(V), duplicate_vertex(V), unknown_type(V, Type),
%       bad_role(V, Role);
%     - unknown_feature(V, Term): a feature other than height/2,
%       height_dev/2, area/2, center/4 and max_width/1 (a misspelt name);
%     - missing_feature(V, Name), bad_feature(V, Term) (a value that is not a
%       finite number within 1e6, or a negative epsilon, deviation or area),
%       height_not_metres(V, H) (a height outside 0-3 m: in cm, or below the
%       floor), duplicate_feature(V, Name), duplicate_placement(V, Name) (a feature
%       or placement given twice: only the first would be used);
%     - bad_placement(V, Term), placement_not_list(V, Term),
%       unknown_opposite(V, O),
%       asymmetric_opposites(V, O) (V lists O but O does not list V),
%       opposites_same_side(V, O), opposites_seen_together(V, O) (one of
%       them faces up or any side, so a view would show both);
%     - edge_to_unknown_vertex(A, B) (also an unbound end), self_edge(V),
%       duplicate_edge(A, B),
%       unconnected_vertex(V) (no edge reaches it from the main node);
%     - bad_weights(View, Term) (not a list Vertex-Weight, or a weight that
%       is not a number in [0, 1]), unknown_view(View) (also an unbound one),
%       several_weights(View) (weights/3 twice for one view),
%       weights_not_summing_to_one(View, Sum) (tolerance 0.005),
%       weights_vertices(View, Vs) (not exactly the view's vertices).

domus_load_model_file(File) :-
    load_model_file(File, domus_load_model_file/1).

load_model_file(File0, PI) :-
    checked_model_file(File0, PI, Model),
    absolute_file_name(File0, File),
    store_loaded_model(Model, File).

% checked_model_file(+File, +PI, -Model): the sound model of File (nothing stored).
checked_model_file(File0, PI, Model) :-
    must_be(text, File0),
    absolute_file_name(File0, File),
    (   exists_file(File)                   % a regular file (or a link to one)
    ->  true
    ;   access_file(File, exist)
    ->  (   exists_directory(File)
        ->  format(string(Msg), "the model file ~w is a directory, not a regular file", [File])
        ;   format(string(Msg), "the model file ~w is not a regular file (a device or a FIFO?)",
                   [File])
        ),
        throw(error(permission_error(open, source_sink, File), context(PI, Msg)))
    ;   format(string(Msg), "no such model file: ~w", [File]),
        throw(error(existence_error(file, File), context(PI, Msg)))
    ),
    read_file_terms(File, Terms),
    check_model_terms(File, Terms, PI, Model).

read_file_terms(File, Terms) :-
    setup_call_cleanup(
        open(File, read, In),
        read_terms(In, Terms),
        close(In)).

read_terms(In, Terms) :-
    read_term(In, T, [syntax_errors(error)]),
    (   T == end_of_file
    ->  Terms = []
    ;   Terms = [T|Rest],
        read_terms(In, Rest)
    ).

fault(File, Model, Fault, PI) :-
    fault_text(Fault, Text),
    format(string(Msg), "domus model ~w in ~w: ~w", [Model, File, Text]),
    throw(error(domain_error(domus_model, model_fault(File, Model, Fault)),
                context(PI, Msg))).

% check_model_terms(+File, +Terms, +PI, -Model): Model = model(Name, Props, Main, Vertices,
% Edges, Weights), Vertices a list vertex(V, Type, Role, Features, Placement).
check_model_terms(File, Terms, PI, model(Name, Props, Main, Vertices, Edges, Weights)) :-
    include([T]>>(nonvar(T), T = model(_, _)), Terms, ModelFacts),   % a bare variable is no model
    (   ModelFacts = [model(Name, Props)]
    ->  true
    ;   ModelFacts == []
    ->  fault(File, '?', no_model, PI)
    ;   findall(N, member(model(N, _), ModelFacts), Ns),
        fault(File, '?', several_models(Ns), PI)
    ),
    (   atom(Name)
    ->  true
    ;   var(Name)                                        % model(Stool, ...)
    ->  fault(File, '?', bad_model_name(Name), PI)
    ;   fault(File, Name, bad_model_name(Name), PI)
    ),
    (   is_list(Props), \+ ( member(P, Props), var(P) )
    ->  true
    ;   fault(File, Name, bad_model_properties(Props), PI)
    ),
    check_kind(File, Name, Props, PI),
    (   member(P, Props), derived_property(P)      % domus_model_property/2 would give two
    ->  fault(File, Name, derived_property(P), PI)
    ;   true
    ),
    forall(member(T, Terms), check_fact(File, Name, T, PI)),
    findall(vertex(V, Ty, R, F, P), member(vertex(Name, V, Ty, R, F, P), Terms), Vertices),
    findall(A-B, member(edge(Name, A, B), Terms), Edges),
    findall(View-Ws, member(weights(Name, View, Ws), Terms), Weights),
    findall(M, member(main(Name, M), Terms), Mains),
    (   Mains = [Main], atom(Main)
    ->  true
    ;   Mains = [Main]
    ->  fault(File, Name, main_not_vertex(Main), PI)
    ;   Mains == []
    ->  fault(File, Name, missing_main, PI)
    ;   fault(File, Name, several_mains(Mains), PI)
    ),
    check_vertices(File, Name, Vertices, PI),
    (   memberchk(vertex(Main, MainType, _, _, MainP), Vertices)
    ->  (   MainType == horizontal
        ->  true
        ;   fault(File, Name, main_not_horizontal(Main), PI)
        ),
        (   memberchk(faces(S), MainP), side(S)   % every view shows the main node
        ->  fault(File, Name, main_faces_side(Main, S), PI)
        ;   true
        )
    ;   fault(File, Name, main_not_vertex(Main), PI)
    ),
    forall(( member(vertex(V, _, _, F, _), Vertices), V \== Main,
             memberchk(max_width(_), F) ),
           fault(File, Name, max_width_not_main(V), PI)),
    check_edges(File, Name, Vertices, Edges, PI),
    check_connected(File, Name, Main, Vertices, Edges, PI),
    check_opposites(File, Name, Vertices, PI),
    check_weights(File, Name, model(Name, Props, Main, Vertices, Edges, []), Weights, PI),
    forall(( member(vertex(V, horizontal, _, _, _), Vertices), V \== Main ),
           print_message(warning, domus_model_warning(File, Name, second_horizontal(V)))).

% check_kind(+File, +Name, +Props, +PI): at most one kind(K), K category or instance, and at
% most one category(C), C an atom, only in an instance model and not the model itself.  A
% category need not be loaded: instance models may be loaded before their category, or
% without it (docs/learning.md §5), so an unknown category is not a fault.
check_kind(File, Name, Props, PI) :-
    findall(K, member(kind(K), Props), Kinds),
    (   Kinds = [_, _|_]
    ->  fault(File, Name, several_kinds(Kinds), PI)
    ;   Kinds = [K], \+ ( atom(K), model_kind(K) )
    ->  fault(File, Name, unknown_kind(K), PI)
    ;   true
    ),
    findall(C, member(category(C), Props), Cats),
    (   Cats = []
    ->  true
    ;   Cats = [_, _|_]
    ->  fault(File, Name, several_categories(Cats), PI)
    ;   Cats = [C], \+ atom(C)
    ->  fault(File, Name, bad_category(C), PI)
    ;   Kinds \== [instance]
    ->  Cats = [C], fault(File, Name, category_not_instance(C), PI)
    ;   Cats == [Name]
    ->  fault(File, Name, category_is_itself(Name), PI)
    ;   true
    ).

% The properties domus_model_property/2 derives from the model itself.
derived_property(file(_)).
derived_property(main(_)).
derived_property(vertices(_)).
derived_property(edges(_)).
derived_property(views(_)).

model_kind(category).
model_kind(instance).

check_fact(File, Name, T, PI) :-
    (   nonvar(T), fact_model(T, M)
    ->  (   M == Name
        ->  true
        ;   fault(File, Name, other_model(T), PI)
        )
    ;   fault(File, Name, unknown_fact(T), PI)
    ).

fact_model(model(M, _), M).
fact_model(main(M, _), M).
fact_model(vertex(M, _, _, _, _, _), M).
fact_model(edge(M, _, _), M).
fact_model(weights(M, _, _), M).

component_type(horizontal).
component_type(vertical).
component_type(leg).

check_vertices(File, Name, Vertices, PI) :-
    findall(V, member(vertex(V, _, _, _, _), Vertices), Vs),
    (   msort(Vs, Sorted), sort(Vs, Set), Sorted \== Set
    ->  append(_, [D, D|_], Sorted),
        fault(File, Name, duplicate_vertex(D), PI)
    ;   true
    ),
    forall(member(vertex(V, Type, Role, Features, Placement), Vertices),
           check_vertex(File, Name, V, Type, Role, Features, Placement, PI)).

check_vertex(File, Name, V, Type, Role, Features, Placement, PI) :-
    (   atom(V)
    ->  true
    ;   fault(File, Name, bad_vertex_name(V), PI)
    ),
    (   atom(Type), component_type(Type)
    ->  true
    ;   fault(File, Name, unknown_type(V, Type), PI)
    ),
    (   atom(Role)
    ->  true
    ;   fault(File, Name, bad_role(V, Role), PI)
    ),
    (   is_list(Features)
    ->  true
    ;   fault(File, Name, bad_feature(V, Features), PI)
    ),
    forall(member(F, Features), check_feature(File, Name, V, F, PI)),
    forall(member(Req, [height, height_dev, area]),
           (   ( member(F, Features), functor(F, Req, 2) )
           ->  true
           ;   fault(File, Name, missing_feature(V, Req), PI)
           )),
    (   is_list(Placement)
    ->  true
    ;   fault(File, Name, placement_not_list(V, Placement), PI)
    ),
    forall(member(P, Placement), check_placement(File, Name, V, P, PI)),
    (   repeated_name(Features, FN)
    ->  fault(File, Name, duplicate_feature(V, FN), PI)
    ;   repeated_name(Placement, PN)
    ->  fault(File, Name, duplicate_placement(V, PN), PI)
    ;   true
    ).

% repeated_name(+Terms, -Name): two of Terms have the functor Name.  Only the first would be
% used (memberchk/2), so a second one is a mistake that must not pass silently.
repeated_name(Terms, Name) :-
    findall(N, ( member(T, Terms), functor(T, N, _) ), Ns),
    msort(Ns, Sorted),
    append(_, [Name, Name|_], Sorted),
    !.

check_feature(File, Name, V, F, PI) :-
    (   var(F)
    ->  fault(File, Name, bad_feature(V, F), PI)
    ;   \+ ( callable(F), functor(F, FN0, _), memberchk(FN0, [height, height_dev, area, center, max_width]) )
    ->  fault(File, Name, unknown_feature(V, F), PI)      % a misspelt name: heigth(0.5, 0.1)
    ;   F = height(Val, _), number(Val), Val =:= Val, \+ ( Val >= 0, Val =< 3.0 )
    ->  fault(File, Name, height_not_metres(V, Val), PI)  % height(80, 10): centimetres
    ;   F =.. [FN, Val, Eps],
        memberchk(FN, [height, height_dev, area]),
        finite(Val), finite(Eps), Eps >= 0,
        ( FN == height -> true ; Val >= 0 )
    ->  true
    ;   F = center(X, Y, Z, Eps),
        finite(X), finite(Y), finite(Z), finite(Eps), Eps >= 0
    ->  true
    ;   F = max_width(W), finite(W), W > 0
    ->  true
    ;   fault(File, Name, bad_feature(V, F), PI)
    ).

% finite(+X): X is a finite number of at most 1e6 in size: the bound of every measurement
% Domus takes (the map's, the simulator's). Models in other units than metres stay possible
% (the paper's Table 2 and 3 areas are in cm^2), but a height of 1e29 is no measurement and
% the similarity's arithmetic on it would lose every digit of what it is compared with.
finite(X) :-
    number(X),
    X =:= X,
    abs(X) =< 1.0e6.

side(front).
side(back).
side(left).
side(right).

check_placement(File, Name, V, P, PI) :-
    (   P = faces(S), atom(S), ( side(S) ; memberchk(S, [up, any]) )
    ->  true
    ;   P = at(S), atom(S), ( side(S) ; S == centre )
    ->  true
    ;   P = relation(R), atom(R), memberchk(R, [above, below, across, rising, under, touching])
    ->  true
    ;   P = front(S), atom(S), memberchk(S, [long_side, short_side, any])
    ->  true
    ;   P = opposites(Os), is_list(Os), maplist(atom, Os)
    ->  true
    ;   fault(File, Name, bad_placement(V, P), PI)
    ).

check_edges(File, Name, Vertices, Edges, PI) :-
    forall(member(A-B, Edges),
           (   (   atom(A), atom(B),          % memberchk/2 would bind an unbound end
                   memberchk(vertex(A, _, _, _, _), Vertices),
                   memberchk(vertex(B, _, _, _, _), Vertices)
               ->  true
               ;   fault(File, Name, edge_to_unknown_vertex(A, B), PI)
               ),
               (   A == B
               ->  fault(File, Name, self_edge(A), PI)
               ;   true
               )
           )),
    findall(K, (member(A-B, Edges), msort([A, B], K)), Keys),
    (   msort(Keys, Sorted), sort(Keys, Set), Sorted \== Set
    ->  append(_, [[X, Y], [X, Y]|_], Sorted),
        fault(File, Name, duplicate_edge(X, Y), PI)
    ;   true
    ).

check_connected(File, Name, Main, Vertices, Edges, PI) :-
    reachable([Main], Edges, [Main], Reached),
    forall(member(vertex(V, _, _, _, _), Vertices),
           (   memberchk(V, Reached)
           ->  true
           ;   fault(File, Name, unconnected_vertex(V), PI)
           )).

reachable([], _, Seen, Seen).
reachable([V|Vs], Edges, Seen, Reached) :-
    findall(W, ( ( member(V-W, Edges) ; member(W-V, Edges) ), \+ memberchk(W, Seen) ), New0),
    sort(New0, New),
    append(Seen, New, Seen1),
    append(Vs, New, Queue),
    reachable(Queue, Edges, Seen1, Reached).

vertex_opposites(Vertices, V, Os) :-
    memberchk(vertex(V, _, _, _, P), Vertices),
    (   memberchk(opposites(Os0), P) -> Os = Os0 ; Os = [] ).

vertex_faces(Vertices, V, S) :-
    memberchk(vertex(V, _, _, _, P), Vertices),
    (   memberchk(faces(S0), P) -> S = S0 ; S = any ).

check_opposites(File, Name, Vertices, PI) :-
    forall(( member(vertex(V, _, _, _, _), Vertices),
             vertex_opposites(Vertices, V, Os),
             member(O, Os) ),
           (   memberchk(vertex(O, _, _, _, _), Vertices)
           ->  (   vertex_opposites(Vertices, O, Back), memberchk(V, Back)
               ->  true
               ;   fault(File, Name, asymmetric_opposites(V, O), PI)
               ),
               vertex_faces(Vertices, V, SV),
               vertex_faces(Vertices, O, SO),
               (   SV == SO, side(SV)
               ->  fault(File, Name, opposites_same_side(V, O), PI)
               ;   ( \+ side(SV) ; \+ side(SO) )
               ->  fault(File, Name, opposites_seen_together(V, O), PI)
               ;   true
               )
           ;   fault(File, Name, unknown_opposite(V, O), PI)
           )).

check_weights(File, Name, Model, Weights, PI) :-
    findall(View, member(View-_, Weights), Views0),
    (   msort(Views0, SortedViews), append(_, [D, D2|_], SortedViews), D == D2
    ->  fault(File, Name, several_weights(D), PI)      % only the first would be used
    ;   true
    ),
    forall(member(View-Ws, Weights),
           (   (   atom(View)                 % memberchk/2 would bind an unbound view
               ->  true
               ;   fault(File, Name, unknown_view(View), PI)
               ),
               (   is_list(Ws),               % a share each: in [0, 1], so the sum is finite
                   forall(member(E, Ws), ( nonvar(E), E = V-W, atom(V), finite(W),
                                           W >= 0, W =< 1 ))
               ->  true
               ;   fault(File, Name, bad_weights(View, Ws), PI)
               ),
               (   model_views(Model, Views), memberchk(view(View, VVs, _), Views)
               ->  true
               ;   fault(File, Name, unknown_view(View), PI)
               ),
               pairs_keys_values(Ws, Keys, Vals),
               sum_list(Vals, Sum),
               (   abs(Sum - 1.0) =< 0.005
               ->  true
               ;   fault(File, Name, weights_not_summing_to_one(View, Sum), PI)
               ),
               msort(Keys, SK), msort(VVs, SV),
               (   SK == SV
               ->  true
               ;   fault(File, Name, weights_vertices(View, Keys), PI)
               )
           )).

store_model(model(Name, Props, Main, Vertices, Edges, Weights), File) :-
    retract_model(Name),
    assertz(m_model(Name, Props, File)),
    assertz(m_main(Name, Main)),
    forall(member(vertex(V, T, R, F, P), Vertices), assertz(m_vertex(Name, V, T, R, F, P))),
    forall(member(A-B, Edges), assertz(m_edge(Name, A, B))),
    forall(member(View-Ws, Weights), assertz(m_weights(Name, View, Ws))).

retract_model(Name) :-
    retractall(m_model(Name, _, _)),
    retractall(m_main(Name, _)),
    retractall(m_vertex(Name, _, _, _, _, _)),
    retractall(m_edge(Name, _, _)),
    retractall(m_weights(Name, _, _)).

%!  domus_unload_model(+Name) is det.
%
%   Forgets model Name (nothing happens when it is not loaded).

domus_unload_model(Name) :-
    must_be(atom, Name),
    retract_model(Name).

                 /*******************************
                 *           QUERIES            *
                 *******************************/

%!  domus_model(?Name) is nondet.
%
%   Name is a loaded model.

domus_model(Name) :-
    m_model(Name, _, _).

%!  domus_model_property(?Name, ?Property) is nondet.
%
%   Property of a loaded model: file(File) (the file it was loaded from, or
%   the file(F) domus_instance_model/4 wrote it to; instance(Category) for
%   an instance model made in memory; domus_write_model/2 does not change
%   it), kind(Kind) (category or
%   instance), description(Text), main(Vertex), vertices(N), edges(N),
%   views(ViewNames) or any other property of its model/2 fact.

domus_model_property(Name, Property) :-
    m_model(Name, Props, File),
    (   Property = file(File)
    ;   m_main(Name, M), Property = main(M)
    ;   aggregate_all(count, m_vertex(Name, _, _, _, _, _), N), Property = vertices(N)
    ;   aggregate_all(count, m_edge(Name, _, _), N), Property = edges(N)
    ;   domus_model_term(Name, T), model_views(T, Vs),
        findall(V, member(view(V, _, _), Vs), VNs), Property = views(VNs)
    ;   member(Property, Props)
    ).

%!  domus_model_vertex(?Name, ?Vertex, ?Type, ?Role, ?Features, ?Placement) is nondet.
%
%   A vertex of a loaded model as written in its file: Type horizontal,
%   vertical or leg; Features a list height(V, Eps), height_dev(V, Eps),
%   area(V, Eps) [m, m, m^2] and optionally center(DX, DY, DZ, Eps) [m] and,
%   on the main node, max_width(W) [m];
%   Placement a list of faces(Side), at(Side), relation(R), front(Side) (main
%   node), opposites(Vs).

domus_model_vertex(Name, V, T, R, F, P) :-
    m_vertex(Name, V, T, R, F, P).

%!  domus_model_main(?Name, ?Vertex) is nondet.
%
%   Vertex is the main node of model Name.

domus_model_main(Name, V) :-
    m_main(Name, V).

%!  domus_model_edge(?Name, ?A, ?B) is nondet.
%
%   A and B are adjacent vertices of model Name, as written in the file
%   (the graph is undirected: each edge is given once).

domus_model_edge(Name, A, B) :-
    m_edge(Name, A, B).

%!  domus_model_weights(?Name, ?View, ?Weights) is nondet.
%
%   Weights (a list Vertex-Weight summing to 1) given explicitly in the file
%   of model Name for View, overriding the area shares of library(domus_views).

domus_model_weights(Name, View, Ws) :-
    m_weights(Name, View, Ws).

%!  domus_model_term(+Name, -Term) is semidet.
%
%   Term is the whole of loaded model Name:
%   model(Name, Props, Main, Vertices, Edges, Weights) with Vertices a list
%   vertex(V, Type, Role, Features, Placement), Edges a list A-B and Weights
%   a list View-[Vertex-Weight].  Fails when Name is not loaded.

domus_model_term(Name, model(Name, Props, Main, Vertices, Edges, Weights)) :-
    m_model(Name, Props, _),
    m_main(Name, Main),
    findall(vertex(V, T, R, F, P), m_vertex(Name, V, T, R, F, P), Vertices),
    findall(A-B, m_edge(Name, A, B), Edges),
    findall(View-Ws, m_weights(Name, View, Ws), Weights).

                 /*******************************
                 *            JSON              *
                 *******************************/

%!  domus_models_json(+Names, -JSON) is det.
%
%   JSON is a string: the models Names (a list, or `all`) with their views and
%   view weights, as read by the C++ core (domus::models_from_json, see
%   docs/models.md "JSON form").  For the `domus` command and the benchmark.

domus_models_json(Names0, JSON) :-
    (   Names0 == all
    ->  findall(N, m_model(N, _, _), Names)
    ;   must_be(list(atom), Names0),
        Names = Names0
    ),
    maplist(model_dict, Names, Dicts),
    with_output_to(string(JSON),
                   json_write_dict(current_output, _{models: Dicts}, [width(0)])).

model_dict(Name, Dict) :-
    (   domus_model_term(Name, T)
    ->  true
    ;   existence_error(domus_model, Name)
    ),
    T = model(Name, _, Main, Vertices, Edges, _),
    maplist(vertex_dict, Vertices, VDs),
    findall([A, B], member(A-B, Edges), EL),
    model_views(T, Views),
    maplist(view_dict, Views, VwDs),
    Dict = _{name: Name, main: Main, vertices: VDs, edges: EL, views: VwDs}.

vertex_dict(vertex(V, Type, Role, F, P), D) :-
    memberchk(height(H, HE), F),
    memberchk(height_dev(S, SE), F),
    memberchk(area(A, AE), F),
    ( memberchk(faces(Fa), P) -> true ; Fa = any ),
    ( memberchk(at(At), P) -> true ; At = centre ),
    ( memberchk(relation(R), P) -> true ; default_relation(Type, R) ),
    ( memberchk(front(Fr), P) -> true ; Fr = any ),
    D0 = _{name: V, type: Type, role: Role, height: [H, HE], height_dev: [S, SE],
           area: [A, AE], faces: Fa, at: At, relation: R, front: Fr},
    (   memberchk(center(X, Y, Z, CE), F)
    ->  D1 = D0.put(center, [X, Y, Z, CE])
    ;   D1 = D0
    ),
    (   memberchk(max_width(W), F)
    ->  D = D1.put(max_width, W)
    ;   D = D1
    ).

default_relation(horizontal, touching).
default_relation(vertical, touching).
default_relation(leg, under).

view_dict(view(Name, Vs, Ws), _{name: Name, vertices: Vs, weights: Ws}).

% model_views(+ModelTerm, -Views): views with weights, from library(domus_views)
model_views(T, Views) :-
    domus_views:model_term_views(T, Views).

%!  export_json(+File) is det.
%
%   Writes domus_models_json(all, JSON) to File.

export_json(File) :-
    must_be(text, File),
    check_model_output(File, export_json/1),
    domus_models_json(all, JSON),
    setup_call_cleanup(open(File, write, S), write(S, JSON), close(S)).

                 /*******************************
                 *       INSTANCE MODELS        *
                 *******************************/

%!  domus_instance_model(+Category, +Name, +Measured, +Options) is det.
%
%   Makes an instance model Name of one particular piece from category model
%   Category (core paper §4: "the particular model of each piece of
%   furniture"): the same graph, with the feature values of the vertices in
%   Measured replaced by measured ones and their epsilon narrowed.  Measured
%   is a list Vertex-Features, Features a list of height(V), height_dev(V),
%   area(V) (e.g. from a recognition's matched components, see
%   domus_recognise:domus_instance_from_furniture/3).  Vertices not in
%   Measured keep the category's values.  The new model is checked like a
%   loaded one and stored (kind(instance), category(Category)).
%
%   Options:
%     - tolerance(+F), min_epsilon(+M): epsilon of every measured feature
%       = max(M, F * |value|) [m or m^2].  Without either, a measured feature
%       gets the epsilon floors of a learned model (docs/learning.md §4, the
%       defaults of domus::LearnParams), those of one piece measured in one
%       frame: height 0.02 m, height_dev 0.01 m, area max(0.01 m^2, 15 %), so
%       that the instance is tighter than its category.  Given one, the
%       other defaults to F = 0.15, M = 0.01.
%     - file(+File): also write the model to File (domus_write_model/2).
%
%   Everything is checked before the model is stored:
%
%   @error existence_error(domus_model, Category) if no such model is
%   loaded; existence_error(model_vertex, V) for a measured vertex that
%   Category does not have.
%   @error permission_error(replace, category_model, Name) if Name is a
%   loaded category model (an instance replaces only an instance).
%   @error type_error(pair, E), domain_error(measured_feature, F),
%   type_error(number, X), domain_error(Feature, X) for a bad entry of
%   Measured (a height outside 0-3 m; a height_dev or area not finite,
%   beyond 1e6 or negative); domain_error(measured_once, V) or domain_error(measured_once,
%   V-Feature) for a vertex or a feature of it given twice.
%   @error domain_error(domus_model, model_fault(instance(Category), Name,
%   Fault)) when the new model fails the checks of a loaded one (e.g.
%   bad_feature(V, F) for an epsilon beyond 1e6 from a large tolerance).
%   @error domain_error(domus_instance_option, O) for an unknown option;
%   domain_error(tolerance, F), domain_error(min_epsilon, M) for a value
%   that is not a finite number >= 0.
%   @error existence_error(directory, Dir), permission_error(open,
%   source_sink, Abs) if file(File) cannot be written;
%   permission_error(replace, model_file, Abs) if it exists and is not a
%   model file of Name alone (domus_write_model/2).

domus_instance_model(Category, Name, Measured, Options) :-
    must_be(atom, Category),
    must_be(atom, Name),
    must_be(list, Measured),
    must_be(list, Options),
    forall(member(O, Options), check_instance_option(O)),
    (   ( memberchk(tolerance(_), Options) ; memberchk(min_epsilon(_), Options) )
    ->  option_value(Options, tolerance, 0.15, Tol0),
        option_value(Options, min_epsilon, 0.01, MinE0),
        Eps = given(Tol0, MinE0)
    ;   Eps = learned
    ),
    (   domus_model_term(Category, model(_, Props0, Main, Vs0, Edges, _))
    ->  true
    ;   format(string(MsgC), "no model ~q is loaded (domus_model(M) lists them)", [Category]),
        throw(error(existence_error(domus_model, Category), context(domus_instance_model/4, MsgC)))
    ),
    (   m_model(Name, NameProps, _),
        \+ memberchk(kind(instance), NameProps)
    ->  format(string(Msg), "~q is a category model; an instance model does not replace it", [Name]),
        throw(error(permission_error(replace, category_model, Name), context(domus_instance_model/4, Msg)))
    ;   true
    ),
    forall(member(M, Measured), check_measured(Category, Vs0, M)),
    check_measured_once(Measured),
    (   memberchk(file(Out), Options)
    ->  check_model_output(Out, Name, domus_instance_model/4)
    ;   true
    ),
    maplist(instance_vertex(Measured, Eps), Vs0, Vs),
    exclude([P]>>(P = kind(_) ; P = category(_) ; P = description(_)), Props0, Props1),
    format(string(D), "instance of ~w", [Category]),
    Props = [kind(instance), category(Category), description(D)|Props1],
    Terms0 = [model(Name, Props), main(Name, Main)],
    findall(vertex(Name, V, T, R, F, P), member(vertex(V, T, R, F, P), Vs), VTs),
    findall(edge(Name, A, B), member(A-B, Edges), ETs),
    append([Terms0, VTs, ETs], Terms),
    File = instance(Category),
    check_model_terms(File, Terms, domus_instance_model/4, Model),
    store_model(Model, File),
    (   memberchk(file(Out), Options)
    ->  domus_write_model(Name, Out),
        absolute_file_name(Out, Abs),
        store_model(Model, Abs)             % file(Abs): where it is now, as a loaded one
    ;   true
    ).

check_instance_option(Opt) :-
    (   var(Opt)
    ->  instantiation_error(Opt)
    ;   compound(Opt), compound_name_arity(Opt, N, 1), memberchk(N, [tolerance, min_epsilon, file])
    ->  arg(1, Opt, V),
        (   var(V)
        ->  instantiation_error(V)
        ;   N == file
        ->  must_be(text, V)
        ;   \+ number(V)
        ->  throw(error(type_error(number, V), context(domus_instance_model/4, N)))
        ;   finite(V), V >= 0
        ->  true
        ;   format(string(Msg), "~w is a finite number >= 0", [N]),
            throw(error(domain_error(N, V), context(domus_instance_model/4, Msg)))
        )
    ;   throw(error(domain_error(domus_instance_option, Opt),
                    context(domus_instance_model/4, "options: tolerance(F), min_epsilon(M), file(F)")))
    ).

% check_measured(+Category, +Vertices, +Entry): Entry of Measured is Vertex-Features, Vertex a
% vertex of Category, Features a list of height(V), height_dev(V), area(V) with V a finite
% number within 1e6 (height_dev and area not negative).
check_measured(Category, Vertices, Entry) :-
    PI = domus_instance_model/4,
    (   var(Entry)
    ->  instantiation_error(Entry)
    ;   Entry = V-Fs
    ->  true
    ;   throw(error(type_error(pair, Entry), context(PI, "Measured is a list of Vertex-Features")))
    ),
    (   atom(V), memberchk(vertex(V, _, _, _, _), Vertices)
    ->  true
    ;   var(V)
    ->  instantiation_error(V)
    ;   format(string(Msg), "~q is no vertex of model ~q", [V, Category]),
        throw(error(existence_error(model_vertex, V), context(PI, Msg)))
    ),
    must_be(list, Fs),
    forall(member(F, Fs),
           (   var(F)
           ->  instantiation_error(F)
           ;   F =.. [N, X], memberchk(N, [height, height_dev, area])
           ->  (   var(X)
               ->  instantiation_error(X)
               ;   \+ number(X)
               ->  format(string(Msg), "~w of vertex ~q is a number [m or m^2]", [N, V]),
                   throw(error(type_error(number, X), context(PI, Msg)))
               ;   N == height, X >= 0, X =< 3.0
               ->  true
               ;   N \== height, finite(X), X >= 0
               ->  true
               ;   N == height
               ->  format(string(Msg), "the height of ~q is a height above the floor in metres, 0 to 3 m", [V]),
                   throw(error(domain_error(N, X), context(PI, Msg)))
               ;   format(string(Msg), "~w of ~q is a finite number within 1e6, not negative", [N, V]),
                   throw(error(domain_error(N, X), context(PI, Msg)))
               )
           ;   throw(error(domain_error(measured_feature, F),
                           context(PI, "measured features are height(V), height_dev(V), area(V)")))
           )).

% check_measured_once(+Measured): no vertex, and no feature of a vertex, is given twice (only
% the first would be used).
check_measured_once(Measured) :-
    PI = domus_instance_model/4,
    pairs_keys(Measured, Vs),
    (   msort(Vs, Sorted), append(_, [V, V|_], Sorted)
    ->  format(string(Msg), "vertex ~q is measured twice (only the first would be used)", [V]),
        throw(error(domain_error(measured_once, V), context(PI, Msg)))
    ;   member(V-Fs, Measured), repeated_name(Fs, N)
    ->  format(string(Msg), "~w of vertex ~q is given twice (only the first would be used)", [N, V]),
        throw(error(domain_error(measured_once, V-N), context(PI, Msg)))
    ;   true
    ).

% check_model_output(+File, +PI): File can be written: its directory exists and it is no
% directory (checked before anything is stored).
check_model_output(File, PI) :-
    absolute_file_name(File, Abs),
    file_directory_name(Abs, Dir),
    (   exists_directory(Abs)
    ->  throw(error(permission_error(open, source_sink, Abs), context(PI, "the model file is a directory")))
    ;   access_file(Abs, exist), \+ exists_file(Abs)      % a device, a FIFO (open/3 waits on it)
    ->  throw(error(permission_error(open, source_sink, Abs),
                    context(PI, "the model file exists and is not a regular file (a device or a FIFO)")))
    ;   \+ exists_directory(Dir)
    ->  throw(error(existence_error(directory, Dir), context(PI, "the model file's directory does not exist")))
    ;   access_file(Abs, write)
    ->  true
    ;   throw(error(permission_error(open, source_sink, Abs), context(PI, "the model file cannot be written")))
    ).

% check_model_output(+File, +Name, +PI): File can take model Name: it can be written, and
% model_file_replaceable/3 says it may be replaced; else permission_error(replace,
% model_file, Abs).
check_model_output(File, Name, PI) :-
    check_model_output(File, PI),
    absolute_file_name(File, Abs),
    model_file_replaceable(Abs, Name, Why),
    (   Why == ok
    ->  true
    ;   format(string(Msg), "~w exists and ~s: a model file is replaced only by a new version of \c
                             the model it holds (~q); choose another file", [Abs, Why, Name]),
        throw(error(permission_error(replace, model_file, Abs), context(PI, Msg)))
    ).

% model_file_replaceable(+File, +Name, -Why): Why is `ok` when File may take model Name: it does
% not exist, is empty, or is a model file of Name and no other model (a new version of it, even
% one with a syntax error further on).  Else Why says what it is ("holds model desk", "is not a
% model file").  The one rule of domus_write_model/2 and `domus learn -o`.
model_file_replaceable(File, Name, Why) :-
    (   \+ exists_file(File)
    ->  Why = ok
    ;   size_file(File, 0)
    ->  Why = ok
    ;   file_models(File, Names, Complete),
        (   Names == [Name]
        ->  Why = ok
        ;   Names \== []
        ->  atomic_list_concat(Names, ', ', Held),
            format(string(Why), "holds model ~w", [Held])
        ;   Complete == false
        ->  Why = "is not readable as Prolog terms (not a model file)"
        ;   Why = "is not a model file"
        )
    ).

% file_models(+File, -Names, -Complete): the names (atoms) of the model/2 facts of File, read,
% not loaded, up to its end (Complete = true) or to the first term that cannot be read (false).
file_models(File, Names, Complete) :-
    catch(setup_call_cleanup(open(File, read, S), read_model_names(S, Names, Complete), close(S)),
          _, ( Names = [], Complete = false )).

read_model_names(S, Names, Complete) :-
    catch(read_term(S, T, []), _, T = '$unreadable'),
    (   T == end_of_file
    ->  Names = [], Complete = true
    ;   T == '$unreadable'
    ->  Names = [], Complete = false
    ;   T = model(N, _), atom(N)
    ->  Names = [N|Ns], read_model_names(S, Ns, Complete)
    ;   read_model_names(S, Names, Complete)
    ).

option_value(Options, Name, Default, Value) :-
    Opt =.. [Name, V],
    (   memberchk(Opt, Options) -> Value = V ; Value = Default ).

instance_vertex(Measured, Eps, vertex(V, T, R, F0, P), vertex(V, T, R, F, P)) :-
    (   memberchk(V-MF, Measured)
    ->  maplist(instance_feature(MF, Eps), F0, F)
    ;   F = F0
    ).

instance_feature(MF, Eps, F0, F) :-
    F0 =.. [N, _, _],
    M =.. [N, X],
    memberchk(M, MF),
    !,
    instance_epsilon(Eps, N, X, E),
    F =.. [N, X, E].
instance_feature(_, _, F, F).

% instance_epsilon(+Eps, +Feature, +Value, -E): given(Tol, Min): max(Min, Tol |Value|);
% learned: the floors of domus::LearnParams (min_height_eps_m, min_height_dev_eps_m,
% min_area_eps_m2 and min_area_eps_frac; tests/cpp/test_kb.cpp checks them against it).
instance_epsilon(given(Tol, Min), _, X, E) :-
    E is max(Min, Tol * abs(X)).
instance_epsilon(learned, N, X, E) :-
    (   N == height -> E = 0.02
    ;   N == height_dev -> E = 0.01
    ;   E is max(0.01, 0.15 * abs(X))                 % area
    ).

%!  domus_write_model(+Name, +File) is det.
%
%   Writes loaded model Name to File in the model file format (so that it is
%   loaded again by domus_load_models/1).  A File that exists is replaced
%   only when it is a model file of Name alone (a new version of it).
%
%   @error permission_error(replace, model_file, Abs) if File exists and is
%   not a model file of Name alone (another model's, or no model file).
%   @error existence_error(directory, Dir), permission_error(open,
%   source_sink, Abs) if File cannot be written.

domus_write_model(Name, File) :-
    must_be(atom, Name),
    must_be(text, File),
    (   domus_model_term(Name, model(_, Props, Main, Vs, Edges, Ws))
    ->  true
    ;   existence_error(domus_model, Name)
    ),
    check_model_output(File, Name, domus_write_model/2),
    setup_call_cleanup(
        open(File, write, S),
        ( format(S, "% Model ~q, written by domus_write_model/2.~n~n", [Name]),
          portray_clause(S, model(Name, Props)),
          portray_clause(S, main(Name, Main)),
          forall(member(vertex(V, T, R, F, P), Vs),
                 portray_clause(S, vertex(Name, V, T, R, F, P))),
          forall(member(A-B, Edges), portray_clause(S, edge(Name, A, B))),
          forall(member(View-W, Ws), portray_clause(S, weights(Name, View, W)))
        ),
        close(S)).

                 /*******************************
                 *           MESSAGES           *
                 *******************************/

fault_text(no_model, "the file defines no model(Name, Properties) fact").
fault_text(derived_property(P), T) :- format(string(T), "model property ~q is derived from the model (file, main, vertices, edges, views): it cannot be given", [P]).
fault_text(defined_in_two_files(F1), T) :- format(string(T), "the model is defined in ~w too (one file per model in a directory)", [F1]).
fault_text(several_models(Ns), T) :- format(string(T), "the file defines several models ~w (one per file)", [Ns]).
fault_text(bad_model_name(N), T) :-
    var(N), !,
    T = "the model name is a variable: a name starting with a capital letter (Stool) is a Prolog variable; write it in lower case (stool) or quote it ('Stool')".
fault_text(bad_model_name(N), T) :- format(string(T), "the model name ~q is not an atom", [N]).
fault_text(bad_model_properties(P), T) :- format(string(T), "model properties ~q are not a list (of bound terms)", [P]).
fault_text(unknown_kind(K), T) :- format(string(T), "kind(~q) is not a kind of model (category or instance)", [K]).
fault_text(several_kinds(Ks), T) :- format(string(T), "several kinds ~q (one kind(category|instance))", [Ks]).
fault_text(bad_category(C), T) :- format(string(T), "category(~q): the category is not an atom (a model name)", [C]).
fault_text(several_categories(Cs), T) :- format(string(T), "several categories ~q (one category(C))", [Cs]).
fault_text(category_not_instance(C), T) :- format(string(T), "category(~q) is given, but only a model of kind(instance) has a category", [C]).
fault_text(category_is_itself(C), T) :- format(string(T), "category(~q) names the model itself", [C]).
fault_text(unknown_fact(F), T) :- format(string(T), "~q is not a model fact (model/2, main/2, vertex/6, edge/3, weights/3)", [F]).
fault_text(other_model(F), T) :- format(string(T), "~q is about another model", [F]).
fault_text(missing_main, "no main(Model, Vertex) fact: the main node is missing").
fault_text(several_mains(Vs), T) :- format(string(T), "several main nodes ~w", [Vs]).
fault_text(main_not_vertex(V), T) :- format(string(T), "the main node ~q is not a vertex", [V]).
fault_text(max_width_not_main(V), T) :- format(string(T), "vertex ~q has max_width(_), which only the main node may have", [V]).
fault_text(main_not_horizontal(V), T) :- format(string(T), "the main node ~q is not a horizontal plane", [V]).
fault_text(main_faces_side(V, S), T) :- format(string(T), "the main node ~q faces ~q; every view shows it, so it faces up or any", [V, S]).
fault_text(duplicate_vertex(V), T) :- format(string(T), "vertex ~q is defined twice", [V]).
fault_text(bad_vertex_name(V), T) :- format(string(T), "vertex name ~q is not an atom", [V]).
fault_text(unknown_type(V, Ty), T) :- format(string(T), "vertex ~q has unknown component type ~q (horizontal, vertical or leg)", [V, Ty]).
fault_text(bad_role(V, R), T) :- format(string(T), "vertex ~q has role ~q, not an atom", [V, R]).
fault_text(duplicate_feature(V, F), T) :- format(string(T), "vertex ~q gives feature ~w twice (only the first would be used)", [V, F]).
fault_text(duplicate_placement(V, P), T) :- format(string(T), "vertex ~q gives placement ~w twice (only the first would be used)", [V, P]).
fault_text(missing_feature(V, F), T) :- format(string(T), "vertex ~q lacks feature ~w(Value, Epsilon)", [V, F]).
fault_text(unknown_feature(V, F), T) :- format(string(T), "vertex ~q has unknown feature ~q (the features are height(Value, Eps), height_dev(Value, Eps), area(Value, Eps), center(X, Y, Z, Eps) and max_width(W))", [V, F]).
fault_text(height_not_metres(V, H), T) :- format(string(T), "vertex ~q has height ~w, not a height above the floor in metres (0 to 3 m; was it in cm?)", [V, H]).
fault_text(bad_feature(V, F), T) :- format(string(T), "vertex ~q has bad feature ~q (finite numbers within 1e6, epsilon >= 0, height_dev and area >= 0, max_width > 0)", [V, F]).
fault_text(placement_not_list(V, P), T) :- format(string(T), "vertex ~q has placement ~q, which is not a list (e.g. [~q])", [V, P, P]).
fault_text(bad_placement(V, P), T) :- format(string(T), "vertex ~q has bad placement ~q (faces(front|back|left|right|up|any), at(front|back|left|right|centre), relation(above|below|across|rising|under|touching), front(long_side|short_side|any), opposites(List))", [V, P]).
fault_text(unknown_opposite(V, O), T) :- format(string(T), "vertex ~q lists opposite ~q, which is not a vertex", [V, O]).
fault_text(asymmetric_opposites(V, O), T) :- format(string(T), "vertex ~q lists ~q as opposite but ~q does not list ~q", [V, O, O, V]).
fault_text(opposites_seen_together(V, O), T) :- format(string(T), "opposite vertices ~q and ~q must each face a side (faces(front|back|left|right)), else a view would show both", [V, O]).
fault_text(opposites_same_side(V, O), T) :- format(string(T), "opposite vertices ~q and ~q face the same side", [V, O]).
fault_text(edge_to_unknown_vertex(A, B), T) :- format(string(T), "edge ~q-~q joins an unknown vertex", [A, B]).
fault_text(self_edge(V), T) :- format(string(T), "edge ~q-~q joins a vertex to itself", [V, V]).
fault_text(duplicate_edge(A, B), T) :- format(string(T), "edge ~q-~q is given twice", [A, B]).
fault_text(unconnected_vertex(V), T) :- format(string(T), "vertex ~q is not connected to the main node", [V]).
fault_text(bad_weights(View, W), T) :- format(string(T), "weights of view ~q are not a list Vertex-Weight, each weight a number in [0, 1]: ~q", [View, W]).
fault_text(several_weights(View), T) :- format(string(T), "weights for view ~q are given twice (only the first would be used)", [View]).
fault_text(unknown_view(View), T) :- format(string(T), "weights for view ~q, which the model does not have", [View]).
fault_text(weights_not_summing_to_one(View, S), T) :- format(string(T), "weights of view ~q sum to ~4f, not 1 (tolerance 0.005)", [View, S]).
fault_text(weights_vertices(View, Vs), T) :- format(string(T), "weights of view ~q name ~w, not exactly the view's vertices", [View, Vs]).

% instance_source(+File, -Text): a model's file, or what made an instance model in memory.
instance_source(instance(C), T) :- !, format(string(T), "an instance of ~w made in memory", [C]).
instance_source(F, F).

:- multifile prolog:message//1.
prolog:message(error(domain_error(domus_model, model_fault(File, Model, Fault)), _)) -->
    { fault_text(Fault, Text) },
    [ 'domus model ~w in ~w: ~w'-[Model, File, Text] ].
prolog:message(domus_model_warning(File, Model, replaces(Old))) -->
    { instance_source(Old, OldText) },
    [ 'domus model ~w in ~w replaces the one of ~w'-[Model, File, OldText] ].
prolog:message(domus_model_warning(File, Model, second_horizontal(V))) -->
    [ 'domus model ~w in ~w: vertex ~q is a second horizontal plane; the recognition''s scene \c
       graph holds no horizontal component but the main plane (docs/models.md §3), so it is \c
       never matched, and its weight lowers every score of the views that show it'-[Model, File, V] ].

                 /*******************************
                 *        DEFAULT MODELS        *
                 *******************************/

load_default_models :-
    domus_models_dir(Dir),
    (   exists_directory(Dir)
    ->  catch(domus_load_models(Dir), E, print_message(error, E))
    ;   true
    ).

:- initialization(load_default_models, now).
