:- module(domus_recognise,
          [ domus_recognise/3,              % +CloudOrScene, -Recognition, +Options
            domus_component_similarity/4,   % +Component, +Model, +Vertex, -Similarity
            domus_component_similarity/5,   % +Component, +Model, +Vertex, -Similarity, +Options
            domus_score_graph/5,            % +Components, +MainId, +Model, -Result, +Options
            domus_furniture_property/2,     % +Furniture, ?Property
            domus_recognition_dict/2,       % +Recognition, -Dict
            domus_instance_from_furniture/3 % +Furniture, +Name, +Options
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(domus)).
:- use_module(library(domus_models)).
:- use_module(library(domus_views)).

/** <module> Recognising furniture from extracted components (core paper §6)

domus_recognise/3 compares every extracted horizontal component with the main
node of every loaded model (library(domus_models)); models whose main-node
similarity reaches the candidate threshold (0.6) are candidates.  For each
candidate the scene graph is built (the main plane plus its adjacent
components: legs under it, vertical planes touching it that reach its height)
and matched against each partial view of the model: the best assignment of
scene components to view vertices (same type, geometrically consistent) is
scored with Eq. 9.  The best class and view is kept, or `unknown` below
min_score.  The search runs in the C++ core (domus/recognition.hpp); see
docs/recognition.md.

```
?- domus_load_cloud('data/pcl/office1.pcd', C),
   domus_recognise(C, recognition(_, Furniture), []),
   member(furniture(Id, Class, Score, _), Furniture).
```
*/

rec_option(candidate_threshold, float).
rec_option(min_score, float).
rec_option(max_occlusion, float).
rec_option(touch_distance, float).
rec_option(leg_margin, float).
rec_option(level_tolerance, float).
rec_option(reach, float).
rec_option(yaw_tolerance, float).
rec_option(view_slack, float).
rec_option(min_match_similarity, float).
rec_option(upright_max_rise, float).
rec_option(strip_max_width, float).
rec_option(strip_min_aspect, float).
rec_option(closed_panel_min_cover, float).
rec_option(closed_panel_min_length, float).
rec_option(main_height_margin, float).
rec_option(box_clutter_max_width, float).
rec_option(band_min_aspect, float).
rec_option(clutter_min_rise, float).
rec_option(clutter_max_rise, float).
rec_option(clutter_min_area_ratio, float).
rec_option(rising_side_min_length, float).
rec_option(raised_top_min_width, float).
rec_option(max_area_excess, float).
rec_option(shelf_margin, float).
rec_option(corner_leg_margin, float).
rec_option(sensor_height, float).
rec_option(unseen_top_min_similarity, float).
rec_option(unseen_top_max_depression, float).
rec_option(vertex_top_margin, float).
rec_option(height_range, float).
rec_option(yaw_from_normal, oneof([true, false])).
rec_option(bulk_top, oneof([true, false])).
rec_option(own_rising_planes, oneof([true, false])).
rec_option(unseen_face_min_angle, float).
rec_option(front_side_min_aspect, float).
rec_option(front_side_min_fill, float).
rec_option(method, oneof([graph_paper, earlier_paper])).

%!  domus_recognise(+CloudOrScene, -Recognition, +Options) is det.
%
%   Recognises the furniture of a cloud (a `domus_cloud` blob, levelled and
%   extracted with domus_scene/3) or of a scene/4 term of domus_scene/3.
%   Recognition is recognition(Scene, Furniture) (docs/recognition.md §5):
%   Furniture a list of furniture(Id, Class, Score, Props), Id f0, f1, ...,
%   one per horizontal component with at least one candidate model, then one
%   per box whose top was not seen (rule 26, main_seen(false)); Class a
%   model name or `unknown`; Score the Eq. 9 similarity in [0, 1]; Props:
%
%     - view(View): full, front_left, front_right, back_left, back_right
%       (`none` when no view of any candidate is consistent);
%     - main(ComponentId);
%     - main_seen(Bool): `false` for a box whose top was not seen (rule 26 of
%       docs/recognition.md): main(ComponentId) is then the vertical plane
%       (its front) it stands on, its top is unmatched, position/1 the middle of
%       the top inferred behind that plane;
%     - matches([match(Vertex, ComponentId, Similarity), ...]): the matched
%       vertices of the best view, in the view's (the model file's) vertex order;
%     - position(point(X, Y, Z)): the centre of the smallest rectangle around
%       the main plane's footprint (Z its height), base frame [m];
%     - yaw(Rad): the piece's front direction (its x axis) in the base frame;
%     - candidates([candidate(Class, Score), ...]): every candidate model, best
%       first, Score its best graph similarity;
%     - components(Cs): the matched scene components (component/3 terms);
%     - part_of(FurnitureId): only when the piece is part of a larger one
%       (its class is then `unknown`; docs/recognition.md §4.4);
%     - main_similarities([Class-S, ...]): the main-node similarities;
%     - adjacent(Ids): the scene graph's other components;
%     - explanation(Hypotheses): every view tried, as
%       hypothesis(Class, View, MainSim, Score, Consistent, Reason,
%       [match(Vertex, ComponentId|none, Similarity, Weight)], Yaw, YawFrom).
%
%   Options (Name(Value)); the others are passed to domus_scene/3 for a cloud:
%
%     - models(+Names): the models to use, a list or `all` (default);
%     - candidate_threshold(+S): main-node similarity of a candidate, default 0.6;
%     - min_score(+S): below it the class is `unknown`, default 0.5;
%     - max_occlusion(+F): a candidate's main plane shows at least 1 - F of
%       the model's smallest main area (area value - epsilon), default 0.5
%       (§6: occlusions up to 50 % of the main plane);
%     - method(+M): `graph_paper` (Eq. 6-8, default) or `earlier_paper` (its
%       Eq. 1-4);
%     - touch_distance(+M) 0.15, leg_margin(+M) 0.10, level_tolerance(+M) 0.10,
%       reach(+M) 0.25, yaw_tolerance(+Deg) 45, view_slack(+M) 0.10,
%       min_match_similarity(+S) 0.05, height_range(+M) 1.0,
%       upright_max_rise(+M) 0.70, strip_max_width(+M) 0.35,
%       strip_min_aspect(+F) 3.0, closed_panel_min_cover(+F) 0.8,
%       closed_panel_min_length(+M) 0.5, main_height_margin(+M) 0.20,
%       box_clutter_max_width(+M) 0.30, band_min_aspect(+F) 8.0,
%       clutter_min_rise(+M) 0.03, clutter_max_rise(+M) 0.25 (0 = off),
%       clutter_min_area_ratio(+F) 2.0, rising_side_min_length(+M) 0.5 (0 = off),
%       raised_top_min_width(+M) 0.07 (0 = off),
%       max_area_excess(+F) 0.2, shelf_margin(+M) 0.10,
%       corner_leg_margin(+M) 0.12, vertex_top_margin(+M) 0.10,
%       front_side_min_aspect(+F) 1.5, front_side_min_fill(+F) 0.5,
%       unseen_face_min_angle(+Deg) 75 (in [0, 90], 90 = off),
%       yaw_from_normal(+Bool) true, bulk_top(+Bool) true,
%       own_rising_planes(+Bool) true,
%       unseen_top_min_similarity(+S) 0.6 (> 1 = off),
%       unseen_top_max_depression(+Deg) 9,
%       sensor_height(+M) (default: from the scene's transform, none for a
%       scene declared in the base frame; NaN turns rule 26 off): see
%       docs/recognition.md
%       (RecognitionParams).
%
%   A hand-written scene's components are checked as they are read: each
%   property is one of domus_component_property/2's, with a value of its
%   type (height, height_dev, area and center required; area, height_dev
%   and pca_values >= 0; pca_vectors three [X,Y,Z] lists; points a count;
%   z_min =< z_max).
%
%   @error domain_error(domus_component_property, P) for an unknown
%   property, type_error(domus_component_property, P) for one that is not
%   Name(Value), domain_error(Name, Value) or type_error(T, Value) for a
%   value out of its domain or of the wrong type.

domus_recognise(Input, recognition(Scene, Furniture), Options) :-
    must_be(list, Options),
    split_options(Options, RecPairs, Models, SceneOpts),
    (   var(Input)
    ->  instantiation_error(Input)
    ;   Input = scene(_, _, _, _)
    ->  Scene = Input,
        (   SceneOpts = [Bad|_]   % extraction options need a cloud
        ->  domain_error(domus_recognise_option, Bad)
        ;   true
        )
    ;   domus_is_cloud(Input)
    ->  domus_scene(Input, Scene, SceneOpts)
    ;   type_error(domus_cloud_or_scene, Input)
    ),
    Scene = scene(Transform, Method, Components, _),
    must_be(list, Components),
    with_sensor_height(RecPairs, Method, Transform, RecPairs1),
    domus_models_json(Models, JSON),
    domus:'$domus_rec_recognise'(Components, JSON, RecPairs1, -1, Detections),
    numbered_furniture(Detections, Components, 0, Furniture).

% The sensor's height (rule 26) from the scene's transform (row-major, sensor -> base: the
% z of its translation), unless given as sensor_height(M). A scene declared in the base
% frame (method identity) says nothing about the sensor: the rule stays off.
with_sensor_height(Pairs, _, _, Pairs) :-
    memberchk(sensor_height-_, Pairs),
    !.
with_sensor_height(Pairs, Method, Transform, [sensor_height-Z|Pairs]) :-
    Method \== identity,
    is_list(Transform),
    length(Transform, 16),
    nth0(11, Transform, Z),
    number(Z),
    !.
with_sensor_height(Pairs, _, _, Pairs).

split_options([], [], all, []).
split_options([O|Os], Rec, Models, Scene) :-
    (   var(O)
    ->  instantiation_error(O)
    ;   O = models(M)
    ->  (   var(M) -> instantiation_error(M) ; true ),
        Models = M, split_options(Os, Rec, _, Scene)
    ;   compound(O), compound_name_arity(O, N, 1), rec_option(N, Type)
    ->  arg(1, O, V),
        check_rec_value(Type, N, V, domus_recognise/3),
        Rec = [N-V|Rec1],
        split_options(Os, Rec1, Models, Scene)
    ;   Scene = [O|Scene1],
        split_options(Os, Rec, Models, Scene1)
    ),
    (   var(Models) -> Models = all ; true ).

% check_rec_value(+Type, +Name, +Value, +PI): Value of option Name (rec_option/2) is of Type.
check_rec_value(float, N, V, PI) :-
    (   number(V) -> true
    ;   var(V) -> instantiation_error(V)
    ;   format(string(Msg), "option ~w needs a number", [N]),
        throw(error(type_error(float, V), context(PI, Msg)))
    ).
check_rec_value(oneof(L), N, V, PI) :-
    (   atom(V), memberchk(V, L) -> true
    ;   var(V) -> instantiation_error(V)
    ;   atomic_list_concat(L, ', ', Alts),
        format(string(Msg), "option ~w is one of ~w", [N, Alts]),
        throw(error(domain_error(N, V), context(PI, Msg)))
    ).

numbered_furniture([], _, _, []).
numbered_furniture([D|Ds], Cs, I, [F|Fs]) :-
    detection_furniture(D, Cs, I, F),
    I1 is I + 1,
    numbered_furniture(Ds, Cs, I1, Fs).

detection_furniture(detection(Main, Label, Score, View, Pos, Yaw, Adj, Cands, Hyps, Best, PartOf, MainSeen),
                    Components, I, furniture(Id, Label, Score, Props)) :-
    atom_concat(f, I, Id),
    findall(match(V, C, S), ( member(match(V, C, S, _), Best), C \== none ), Matches0),
    Matches = Matches0,
    findall(C, member(match(_, C, _), Matches), MatchedIds),
    findall(Comp, ( member(CId, MatchedIds),
                    member(Comp, Components), Comp = component(CId, _, _) ), MatchedComps),
    findall(candidate(Cl, GS), member(candidate(Cl, _, GS), Cands), CandTerms),
    findall(Cl-MS, member(candidate(Cl, MS, _), Cands), MainSims),
    Props0 = [ view(View), main(Main), main_seen(MainSeen), matches(Matches), position(Pos), yaw(Yaw),
               candidates(CandTerms), components(MatchedComps), main_similarities(MainSims),
               adjacent(Adj), explanation(Hyps) ],
    (   PartOf >= 0
    ->  atom_concat(f, PartOf, Owner),
        append(Props0, [part_of(Owner)], Props)
    ;   Props = Props0
    ).

%!  domus_furniture_property(+Furniture, ?Property) is nondet.
%
%   Reads a furniture/4 term of domus_recognise/3: id(Id), class(Class),
%   score(S), or any of its properties.

domus_furniture_property(F, P) :-
    check_furniture(F, domus_furniture_property/2),
    F = furniture(Id, Class, Score, Props),
    (   P = id(Id)
    ;   P = class(Class)
    ;   P = score(Score)
    ;   member(P, Props)
    ).

%!  domus_component_similarity(+Component, +Model, +Vertex, -Similarity) is det.
%!  domus_component_similarity(+Component, +Model, +Vertex, -Similarity, +Options) is det.
%
%   Similarity (Eq. 6-8, or the earlier paper's Eq. 1-4 with option
%   method(earlier_paper)) of a component/3 term to vertex Vertex of loaded
%   model Model; 0 when the types differ.  Option terms(-Terms) unifies
%   Terms with [D_height, D_height_dev, D_area] (graph_paper) or
%   [P_h, P_sigma, P_a] (earlier_paper).
%
%   @error domain_error(method, M) for a method other than graph_paper
%   and earlier_paper; existence_error(domus_model_vertex, Model:Vertex)
%   for a vertex no loaded model has.

domus_component_similarity(C, M, V, S) :-
    domus_component_similarity(C, M, V, S, []).

domus_component_similarity(C, M, V, S, Options) :-
    must_be(atom, M),
    must_be(atom, V),
    must_be(list, Options),
    forall(member(O, Options),
           (   var(O)
           ->  instantiation_error(O)
           ;   O = method(_) -> true
           ;   O = terms(_) -> true
           ;   throw(error(domain_error(domus_similarity_option, O),
                           context(domus_component_similarity/5, "options: method(M), terms(-T)")))
           )),
    (   memberchk(method(Method), Options) -> true ; Method = graph_paper ),
    rec_option(method, MethodType),
    check_rec_value(MethodType, method, Method, domus_component_similarity/5),
    (   domus_model_vertex(M, V, Type, _, F, _)
    ->  true
    ;   existence_error(domus_model_vertex, M:V)
    ),
    memberchk(height(H, HE), F),
    memberchk(height_dev(D, DE), F),
    memberchk(area(A, AE), F),
    domus:'$domus_rec_similarity'(Type, [H, HE, D, DE, A, AE], C, Method, S, Terms),
    (   memberchk(terms(T), Options) -> T = Terms ; true ).

%!  domus_score_graph(+Components, +MainId, +Model, -Result, +Options) is det.
%
%   Scores the scene graph of component MainId (a horizontal component of
%   Components) against every view of loaded model Model, whatever its
%   main-node similarity.  Result is the furniture/4 term domus_recognise/3
%   would make (Class = Model, or unknown below min_score).  Options are the
%   recognition options of domus_recognise/3.

domus_score_graph(Components, MainId, Model, Result, Options) :-
    must_be(list, Components),
    must_be(atom, MainId),
    must_be(atom, Model),
    must_be(list, Options),
    split_options(Options, Pairs, _, Rest),
    (   Rest = [Bad|_]
    ->  throw(error(domain_error(domus_recognise_option, Bad),
                    context(domus_score_graph/5, "not a recognition option")))
    ;   true
    ),
    (   nth0(I, Components, component(MainId, _, _)) -> true
    ;   existence_error(domus_component, MainId)
    ),
    domus_models_json([Model], JSON),
    domus:'$domus_rec_recognise'(Components, JSON, Pairs, I, [D]),
    detection_furniture(D, Components, 0, Result).

%!  domus_recognition_dict(+Recognition, -Dict) is det.
%
%   The JSON form of a recognition's furniture (docs/recognition.md §5): a dict
%   _{furniture: [...]} with per piece id, class, score, view, main,
%   matches [{vertex, component, similarity}], position [x,y,z], yaw,
%   candidates [{class, score}], main_seen (false for a box whose top was not
%   seen, rule 26: main is then its front), and part_of (the id of the piece it
%   is part of) when the piece is part of another.

domus_recognition_dict(R, _{furniture: Ds}) :-
    (   var(R)
    ->  instantiation_error(R)
    ;   R = recognition(_, Furniture), is_list(Furniture)
    ->  true
    ;   throw(error(type_error(recognition, R),
                    context(domus_recognition_dict/2, "expected recognition(Scene, Furniture)")))
    ),
    forall(member(F, Furniture), check_furniture(F, domus_recognition_dict/2)),
    maplist(furniture_dict, Furniture, Ds).

% check_furniture(+F, +PI): F is a furniture(Id, Class, Score, Props) term, Props a list.
check_furniture(F, PI) :-
    (   var(F)
    ->  instantiation_error(F)
    ;   F = furniture(_, _, _, Props), is_list(Props)
    ->  true
    ;   throw(error(type_error(furniture, F), context(PI, "expected furniture(Id, Class, Score, Props)")))
    ).

furniture_dict(furniture(Id, Class, Score, Props), D) :-
    memberchk(view(View), Props),
    memberchk(main(Main), Props),
    memberchk(matches(Ms), Props),
    memberchk(position(point(X, Y, Z)), Props),
    memberchk(yaw(Yaw), Props),
    memberchk(candidates(Cs), Props),
    maplist([match(V, C, S), _{vertex: V, component: C, similarity: S}]>>true, Ms, MDs),
    maplist([candidate(Cl, CS), _{class: Cl, score: CS}]>>true, Cs, CDs),
    (   memberchk(main_seen(Seen), Props) -> true ; Seen = true ),
    D0 = _{id: Id, class: Class, score: Score, view: View, main: Main, main_seen: Seen,
           matches: MDs, position: [X, Y, Z], yaw: Yaw, candidates: CDs},
    (   memberchk(part_of(Owner), Props)
    ->  D = D0.put(part_of, Owner)
    ;   D = D0
    ).

%!  domus_instance_from_furniture(+Furniture, +Name, +Options) is det.
%
%   Makes instance model Name of the recognised piece Furniture (a
%   furniture/4 term whose class is a loaded model): the matched components'
%   height, height_dev and area become the vertices' values
%   (domus_instance_model/4; Options are its options).
%
%   @error instantiation_error if Furniture is unbound; type_error(furniture,
%   F) if it is not a furniture/4 term; domain_error(recognised_furniture,
%   F) for class `unknown` or without matches and components; and the
%   errors of domus_instance_model/4.

domus_instance_from_furniture(Furniture, Name, Options) :-
    check_furniture(Furniture, domus_instance_from_furniture/3),
    Furniture = furniture(_, Class, _, Props),
    must_be(atom, Class),
    (   Class == unknown
    ->  throw(error(domain_error(recognised_furniture, Furniture),
                    context(domus_instance_from_furniture/3,
                            "the furniture was not recognised (class unknown): an instance model needs its class")))
    ;   true
    ),
    (   memberchk(matches(Ms), Props), is_list(Ms),
        memberchk(components(Cs), Props), is_list(Cs)
    ->  true
    ;   throw(error(domain_error(recognised_furniture, Furniture),
                    context(domus_instance_from_furniture/3,
                            "the furniture has no matches(List) and components(List) properties")))
    ),
    findall(V-[height(H), height_dev(D), area(A)],
            ( member(match(V, CId, _), Ms),
              memberchk(component(CId, _, P), Cs),
              memberchk(height(H), P), memberchk(height_dev(D), P), memberchk(area(A), P) ),
            Measured),
    domus_instance_model(Class, Name, Measured, Options).
