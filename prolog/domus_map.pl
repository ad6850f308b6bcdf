:- module(domus_map,
          [ perceive/2,                 % +Recognition, +MapFromBase
            perceive/3,                 % +Recognition, +MapFromBase, +Options
            perceive_cloud/3,           % +Cloud, +MapFromBase, +Options
            scene_recognition/3,        % +Scene, -Recognition, +Options
            map_attach/1,               % +File
            map_attach/2,               % +File, +Options
            map_detach/0,
            map_attached/1,             % -File
            map_clear/0,
            map_snapshot/1,             % +File
            map_compact/0,
            map_instance/3,             % ?Id, ?Class, ?Status
            map_instance_property/2,    % ?Id, ?Property
            map_pose/3,                 % ?Id, -Point, -Yaw
            map_pose_history/2,         % ?Id, -Poses
            map_surface/3,              % ?Surface, ?Instance, -Properties
            map_observation/2,          % ?N, -Properties
            map_last_observation/1,     % -N
            map_updates/2,              % ?N, -Updates
            map_robot_position/1,       % -Point
            map_generation/1,           % -Generation
            map_changes_since/2         % +Generation, -Instances
          ]).
:- use_module(library(persistency)).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).
:- use_module(library(readutil)).
:- use_module(library(domus)).
:- use_module(library(domus_kb)).

:- if(exists_source(library(domus_recognise))).
:- use_module(library(domus_recognise)).
:- endif.

/** <module> Domus world map: furniture instances that follow the furniture

The map holds the furniture the robot has recognised, in the map frame
(metres, z up, the floor at z = 0).  perceive/3 takes one recognised scene
(the recognition/2 term of domus_recognise/3) and the robot's pose map <-
base and updates the map:

  - a detection of the same class within the gate (kb_setting gate, 0.5 m)
    of an instance is that instance: its pose is updated and the old pose
    kept in its history (closest pairs first);
  - any other detection is a new instance, named Class_K (`chair_1`);
  - an instance that was expected in view (its position inside the
    sensor's field of view and range) but not seen is counted; after
    missing_after such observations it is `missing`, after remove_after
    it is removed.

Per surface (every horizontal component of a piece of furniture) the map
stores its measurements in the map frame and, when the scene's cloud is
given, the occupancy grid of what stands on it (domus_surface_occupancy/5),
which place_for/3 needs.

*Persistence.*  The map is event-sourced: every perceive/3 is ONE fact
`event(Seq, Stamp, observation(...))` of library(persistency), written to
the journal and flushed before perceive/3 returns, and the map is the fold
of the events in order.  A perceive that returned is therefore on disk (a
kill -9 loses nothing acknowledged); a perceive cut short by a crash is
either wholly there or wholly absent: map_attach/1 drops an incomplete last
line of the journal (saving it to File.partial) before loading.
map_compact/0 replaces the events by one checkpoint, map_snapshot/1 writes
the current map as a journal another process can attach, map_clear/0
empties it.  Without map_attach/1 the map lives in memory only.

```
?- domus_load_cloud('data/pcl/office1.pcd', C),
   perceive_cloud(C, identity, []),
   map_instance(Id, Class, Status).
```
*/

:- persistent
    event(seq:nonneg, stamp:number, event:any).

% The map: derived from the events (never written directly).
:- dynamic
    st_instance/7,          % Id, Class, Score, Status, FirstObs, LastSeenObs, Unseen
    st_pose/4,              % Id, Obs, point(X,Y,Z), Yaw
    st_surface/4,           % SurfaceId, InstanceId, Role, Props
    st_observation/2,       % N, Props
    st_update/2,            % N, Updates
    st_counter/2,           % Class, LastK
    st_generation/1,        % G: bumped on every change of the map (caches of the queries)
    st_touched/2,           % G, Id: instance Id changed in the event that made generation G
    st_reset/1,             % G: the whole map may have changed at generation G
    st_last_observation/1.  % N: the greatest N of st_observation/2 (map_last_observation/1)

                 /*******************************
                 *           PERCEIVE           *
                 *******************************/

%!  perceive(+Recognition, +MapFromBase) is det.
%!  perceive(+Recognition, +MapFromBase, +Options) is det.
%
%   Updates the map with Recognition, a term recognition(Scene, Furniture)
%   (docs/recognition.md §5: Scene the scene/4 term of domus_scene/3, Furniture
%   a list of furniture(Id, Class, Score, Props)).  MapFromBase is the
%   robot's pose, `identity` or 16 numbers (row-major 4x4, p_map = T *
%   p_base); it must keep z up and the floor at z = 0 (a z translation
%   within the setting max_floor_offset, 0.05 m, is drift, taken as 0).
%   When perceive returns the observation is
%   in the journal (if a map file is attached).  Options:
%
%     - cloud(+Cloud): the scene's cloud (sensor frame, as given to
%       domus_scene/3).  With it every surface gets an occupancy grid;
%       without it place_for/3 has no free space to offer on the surfaces
%       of this observation.
%     - view(+View): where furniture is expected to be seen: `auto`
%       (default: the sensor's frustum, fov_h_deg x fov_v_deg and
%       view_min_range..view_max_range, the optical axis from the scene's
%       transform; for base/z-up inputs x is taken as forward), `all`
%       (everything in the map) or `none`.
%     - gate(+M), missing_after(+N), remove_after(+N): override the
%       settings of the same name (kb_setting/2).
%     - cell(+M), clutter_min(+M), clutter_max(+M): override the
%       occupancy settings occupancy_cell, clutter_min, clutter_max.
%     - stamp(+T): the time of the observation (default: now) [s].
%
%   MapFromBase, and the sensor -> base transform of the Scene, must be
%   rigid motions (see the errors below), checked before the map changes.
%
%   @error type_error(recognition, Recognition) if it is not a
%   recognition/2 term.
%   @error instantiation_error if MapFromBase or one of its numbers is
%   unbound.
%   @error type_error(list, T) if MapFromBase is neither `identity` nor a
%   list; type_error(number, X) for an element X that is not a number.
%   @error domain_error(map_from_base, T) for a transform that is another
%   atom than `identity`, not 16 numbers, or does not keep z up, or whose
%   z translation is more than max_floor_offset (a pose of a frame above
%   the floor, such as base_link: every height would move with it).
%   @error domain_error(rigid_transform, T) for a transform (MapFromBase or
%   the scene's) with a non-finite number or that is not a rigid motion: its
%   3x3 part not a rotation (orthonormal within 1e-3, determinant +1), its
%   last row not 0 0 0 1 (within 1e-6) or a translation beyond 1e6 m.
%   @error domain_error(perceive_option, O) for an unknown option.
%   @error domain_error(score, S) for a furniture's score outside [0, 1];
%   domain_error(stamp, T) for a stamp that is not finite;
%   domain_error(remove_after, N) below missing_after, domain_error(clutter_max,
%   M) not above clutter_min (options or settings).
%   @error domain_error(Name, V) for a measurement of the Furniture that is
%   not finite or beyond 1e6 (m or rad), or a negative area: Name is one of
%   position, yaw, center, height_dev, area, footprint, pca_vectors (the
%   third, a horizontal plane's normal, a unit vector);
%   type_error(number, V) for one that is not a number.  Checked before
%   anything is recorded, so no journalled event can fail when replayed.

perceive(Recognition, MapFromBase) :-
    perceive(Recognition, MapFromBase, []).

perceive(Recognition, MapFromBase, Options) :-
    check_perceive_options(Options),
    check_recognition(Recognition),
    map_from_base_matrix(MapFromBase, perceive/3, M),
    Recognition = recognition(scene(T, Method, _Comps, _Timing), Furniture),
    check_pose(scene_transform, T, perceive/3),
    matrix_list(MB, T),
    mat_mul(M, MB, MS),                               % map <- sensor
    matrix_list(MS, MSList),
    opt(gate, Options, gate, Gate),
    opt(missing_after, Options, missing_after, MA),
    opt(remove_after, Options, remove_after, RA),
    (   MA =< RA
    ->  true
    ;   format(string(MsgR), "remove_after (~w) must be at least missing_after (~w)", [RA, MA]),
        throw(error(domain_error(remove_after, RA), context(perceive/3, MsgR)))
    ),
    occupancy_options(Options, OccOpts),
    (   option_given(cloud(Cloud), Options)
    ->  check_cloud_arg(Cloud)
    ;   Cloud = none
    ),
    maplist(detection(M, MSList, Cloud, OccOpts), Furniture, Dets),
    (   option_given(view(V0), Options) -> true ; V0 = auto ),
    view_spec(V0, Method, MS, View),
    (   option_given(stamp(Stamp), Options)
    ->  must_be(number, Stamp),
        (   finite_number(Stamp)
        ->  true
        ;   throw(error(domain_error(stamp, Stamp), context(perceive/3, "the stamp is a finite time [s]")))
        )
    ;   get_time(Stamp)
    ),
    matrix_list(M, MList),
    Event = observation(MList, View, Dets, params(Gate, MA, RA)),
    with_mutex(domus_map, record_event(Stamp, Event)).

record_event(Stamp, Event) :-
    next_seq(Seq),
    (   db_attached(_)
    ->  assert_event(Seq, Stamp, Event)
    ;   assertz(event(Seq, Stamp, Event))
    ),
    apply_event(Seq, Stamp, Event),
    bump_generation,
    (   Event = checkpoint(_) -> reset_changes ; true ).   % restored the whole map

next_seq(Seq) :-
    (   aggregate_all(max(S), event(S, _, _), Max)
    ->  Seq is Max + 1
    ;   Seq = 1
    ).

perceive_option(cloud(_)).
perceive_option(view(_)).
perceive_option(gate(_)).
perceive_option(missing_after(_)).
perceive_option(remove_after(_)).
perceive_option(cell(_)).
perceive_option(clutter_min(_)).
perceive_option(clutter_max(_)).
perceive_option(stamp(_)).

check_perceive_options(Options) :-
    must_be(list, Options),
    forall(member(O, Options),
           (   var(O)
           ->  instantiation_error(O)
           ;   \+ \+ perceive_option(O)
           ->  (   arg(1, O, V), var(V) -> instantiation_error(V) ; true )
           ;   throw(error(domain_error(perceive_option, O),
                           context(perceive/3, "unknown option")))
           )),
    (   option_given(view(V), Options),
        \+ memberchk(V, [auto, all, none])
    ->  throw(error(domain_error(view, V), context(perceive/3, "view is auto, all or none")))
    ;   true
    ).

option_given(Opt, Options) :-
    memberchk(Opt, Options).

% opt(+Name, +Options, +Setting, -Value): option Name(V) of perceive/3 or the setting.
opt(Name, Options, Setting, Value) :-
    Opt =.. [Name, V],
    (   memberchk(Opt, Options)
    ->  kb_check_setting(Setting, V, perceive/3),   % the setting's type and range
        Value = V
    ;   kb_setting(Setting, Value)
    ).

occupancy_options(Options, [cell(Cell), min_above(Min), max_above(Max)]) :-
    opt(cell, Options, occupancy_cell, Cell),
    opt(clutter_min, Options, clutter_min, Min),
    opt(clutter_max, Options, clutter_max, Max),
    (   Min < Max
    ->  true
    ;   format(string(Msg), "clutter_max (~w) must be above clutter_min (~w)", [Max, Min]),
        throw(error(domain_error(clutter_max, Max), context(perceive/3, Msg)))
    ).

check_recognition(R) :-
    (   var(R)
    ->  instantiation_error(R)
    ;   R = recognition(scene(T, Method, Cs, _), F),
        is_list(T), atom(Method), is_list(Cs), is_list(F)
    ->  true
    ;   throw(error(type_error(recognition, R),
                    context(perceive/3, "expected recognition(scene(T, Method, Components, Timing), Furniture)")))
    ).

check_cloud_arg(C) :-
    (   domus_is_cloud(C)
    ->  true
    ;   throw(error(type_error(domus_cloud, C), context(perceive/3, "cloud(C) needs a cloud")))
    ).

%!  perceive_cloud(+Cloud, +MapFromBase, +Options) is det.
%
%   Extracts the components of Cloud (domus_scene/3), recognises the
%   furniture (scene_recognition/3) and perceives it with the cloud
%   (perceive/3).  Options: scene(+SceneOptions) for domus_scene/3 (e.g.
%   [camera_height(1.2), pitch(30)]), recognise(+RecOptions) for
%   recognition, and the options of perceive/3 but cloud(_) (Cloud is that
%   cloud).  MapFromBase is checked before anything is extracted, with the
%   errors of perceive/3.
%
%   @error domain_error(perceive_cloud_option, cloud(C)) for a cloud(_)
%   option.

perceive_cloud(Cloud, MapFromBase, Options) :-
    map_from_base_matrix(MapFromBase, perceive_cloud/3, _),
    must_be(list, Options),
    (   memberchk(O, Options), nonvar(O), O = cloud(_)
    ->  throw(error(domain_error(perceive_cloud_option, O),
                    context(perceive_cloud/3, "the cloud is the first argument, not an option")))
    ;   true
    ),
    (   select(scene(SO), Options, O1) -> true ; SO = [], O1 = Options ),
    (   select(recognise(RO), O1, O2) -> true ; RO = [], O2 = O1 ),
    domus_scene(Cloud, Scene, SO),
    scene_recognition(Scene, Rec, RO),
    perceive(Rec, MapFromBase, [cloud(Cloud)|O2]).

%!  scene_recognition(+Scene, -Recognition, +Options) is det.
%
%   Recognition of the furniture of Scene.  With library(domus_recognise)
%   (the recognition issue) present it is domus_recognise/3.  Without it
%   every horizontal component becomes a piece of furniture of class
%   `unknown` (score 0), which the queries treat by its measurements alone
%   (place_for/3 works, can_sit/3 and can_lie/3 need classes).

:- if(current_predicate(domus_recognise:domus_recognise/3)).
scene_recognition(Scene, Recognition, Options) :-
    domus_recognise:domus_recognise(Scene, Recognition, Options).
:- else.
scene_recognition(Scene, recognition(Scene, Furniture), _Options) :-
    Scene = scene(_, _, Components, _),
    findall(C, ( member(C, Components), C = component(_, horizontal, _) ), Hs),
    foldl(unknown_furniture, Hs, Furniture, 0, _).

unknown_furniture(C, furniture(Id, unknown, 0.0, Props), K0, K) :-
    K is K0 + 1,
    format(atom(Id), 'f~d', [K0]),
    C = component(CId, _, CP),
    memberchk(center(P), CP),
    memberchk(pca_vectors([[X1,Y1,_]|_]), CP),
    Yaw is atan2(Y1, X1),
    Props = [ view(full), main(CId), matches([]), position(P), yaw(Yaw),
              candidates([]), components([C]) ].
:- endif.

                 /*******************************
                 *          DETECTIONS          *
                 *******************************/

% detection(+M, +MapFromSensor16, +Cloud, +OccOpts, +Furniture, -Det)
detection(M, MS, Cloud, OccOpts, F, Det) :-
    check_furniture_term(F),
    F = furniture(FId, Class, Score, Props),
    must_be(atom, Class),
    check_score(FId, Score),
    (   memberchk(position(P0), Props) -> true
    ;   throw(error(domain_error(furniture_props, Props),
                    context(perceive/3, "furniture needs position(point(X,Y,Z))")))
    ),
    check_measure_point(FId, position, P0),
    transform_point(M, P0, P),
    (   memberchk(yaw(Yaw0), Props) -> check_measure(FId, yaw, Yaw0) ; Yaw0 = 0.0 ),
    matrix_yaw(M, DYaw),
    Yaw is atan2(sin(Yaw0 + DYaw), cos(Yaw0 + DYaw)),
    (   memberchk(main(Main), Props) -> true ; Main = none ),
    (   memberchk(components(Cs), Props) -> true ; Cs = [] ),
    include(is_horizontal, Cs, Hs0),
    (   select(component(Main, horizontal, MP), Hs0, Rest)
    ->  Hs = [component(Main, horizontal, MP)|Rest]
    ;   Hs = Hs0
    ),
    sensor_origin(MS, Origin),
    maplist(surface_measure(M, MS, Origin, Cloud, OccOpts, Class, Main), Hs, Surfaces),
    Det = det(Class, Score, P, Yaw, Surfaces, source(FId, Main)).

is_horizontal(component(_, horizontal, _)).

% check_furniture_term(+F): F is furniture(Id, Class, Score, Props) with Props a list whose
% components(Cs), if given, is a list of component(Id, Type, Props) terms, each horizontal one
% with the measurements the map keeps (center, height_dev, area, footprint): a type_error or a
% domain_error naming what is wrong, not a failure of perceive/3.
check_furniture_term(F) :-
    PI = perceive/3,
    (   var(F)
    ->  instantiation_error(F)
    ;   F = furniture(_, _, _, Props), is_list(Props)
    ->  true
    ;   throw(error(type_error(furniture, F),
                    context(PI, "a recognition's furniture is furniture(Id, Class, Score, Props)")))
    ),
    (   memberchk(components(Cs), Props)
    ->  (   is_list(Cs)
        ->  maplist(check_component_term, Cs)
        ;   throw(error(type_error(list, Cs), context(PI, "components(List) of a furniture")))
        )
    ;   true
    ).

check_component_term(C) :-
    PI = perceive/3,
    (   nonvar(C), C = component(Id, Type, CP), atom(Id), atom(Type), is_list(CP)
    ->  true
    ;   throw(error(type_error(component, C),
                    context(PI, "a component is component(Id, Type, Props), Props a list")))
    ),
    (   Type == horizontal
    ->  forall(member(Name, [center, height_dev, area, footprint]),
               (   T =.. [Name, _], memberchk(T, CP)
               ->  true
               ;   format(string(Msg), "horizontal component ~w has no ~w(_)", [Id, Name]),
                   throw(error(domain_error(component, C), context(PI, Msg)))
               ))
    ;   true
    ).

% check_measure(+Id, +Name, +V): V, the measurement Name of furniture or component Id, is a
% number, finite and within 1e6 (metres, m^2 or radians), so that no arithmetic on it after
% the event is journalled can fail: a type_error or a domain_error naming it otherwise.
check_measure(Id, Name, V) :-
    (   var(V)
    ->  instantiation_error(V)
    ;   \+ number(V)
    ->  format(string(Msg), "~w of ~w must be a number", [Name, Id]),
        throw(error(type_error(number, V), context(perceive/3, Msg)))
    ;   finite_number(V), abs(V) =< 1.0e6, ( Name == area -> V >= 0 ; true )
    ->  true
    ;   (   Name == area
        ->  format(string(Msg), "area of ~w must be finite, not negative and within 1e6 m^2", [Id])
        ;   format(string(Msg), "~w of ~w must be finite and within 1e6 (m or rad)", [Name, Id])
        ),
        throw(error(domain_error(Name, V), context(perceive/3, Msg)))
    ).

check_score(Id, S) :-
    (   var(S)
    ->  instantiation_error(S)
    ;   \+ number(S)
    ->  throw(error(type_error(number, S), context(perceive/3, "a furniture's score is a number")))
    ;   S >= -1.0e-6, S =< 1 + 1.0e-6           % a sum of weighted similarities rounds
    ->  true
    ;   format(string(Msg), "the score of ~w must lie in [0, 1]", [Id]),
        throw(error(domain_error(score, S), context(perceive/3, Msg)))
    ).

check_measure_point(Id, Name, P) :-
    (   var(P)
    ->  instantiation_error(P)
    ;   P = point(X, Y, Z)
    ->  maplist(check_measure(Id, Name), [X, Y, Z])
    ;   format(string(Msg), "~w of ~w must be point(X, Y, Z)", [Name, Id]),
        throw(error(type_error(point, P), context(perceive/3, Msg)))
    ).

surface_measure(M, MS, Origin, Cloud, OccOpts, _Class, Main,
                component(CId, horizontal, CP), surface(Role, CId, Props)) :-
    (   CId == Main -> Role = main ; Role = other ),
    memberchk(center(C0), CP),
    check_measure_point(CId, center, C0),
    transform_point(M, C0, C),
    C = point(_, _, Z),
    memberchk(height_dev(Dev), CP),
    check_measure(CId, height_dev, Dev),
    memberchk(area(Area), CP),
    check_measure(CId, area, Area),
    memberchk(footprint(F0), CP),
    must_be(list, F0),
    forall(member(V, F0),
           (   V = X-Y
           ->  check_measure(CId, footprint, X), check_measure(CId, footprint, Y)
           ;   throw(error(type_error(pair, V),
                           context(perceive/3, "a footprint is a list of X-Y pairs")))
           )),
    maplist(transform_xy(M), F0, Poly),
    (   memberchk(pca_vectors([_, _, N0]), CP)
    ->  (   N0 = [NX0, NY0, NZ0]
        ->  maplist(check_measure(CId, pca_vectors), N0)
        ;   throw(error(type_error(list, N0),
                        context(perceive/3, "pca_vectors holds three [X,Y,Z] lists")))
        ),
        (   abs(sqrt(NX0**2 + NY0**2 + NZ0**2) - 1) =< 0.01
        ->  true
        ;   throw(error(domain_error(pca_vectors, N0),
                        context(perceive/3, "the plane's normal (its third pca vector) is a unit vector")))
        ),
        ( NZ0 < 0 -> NB = [-NX0, -NY0, -NZ0] ; NB = N0 ),
        rotate(M, NB, [NX, NY, NZ])
    ;   NX = 0.0, NY = 0.0, NZ = 1.0
    ),
    Tilt is acos(min(1.0, abs(NZ))) * 180 / pi,
    point_distance(Origin, C, Range),
    Props0 = [ height(Z), height_dev(Dev), area(Area), tilt_deg(Tilt),
               center(C), normal(NX, NY, NZ), polygon(Poly), range(Range) ],
    (   ( Cloud == none ; Tilt > 80 )   % no surface to stand things on (occupancy refuses it)
    ->  Props = Props0
    ;   domus_surface_occupancy(Cloud, MS, plane(C, normal(NX, NY, NZ), Poly), Grid,
                                [plane_dev(Dev)|OccOpts])
    ->  append(Props0, [occupancy(Grid)], Props)
    ;   Props = Props0
    ).

sensor_origin(MS, point(X, Y, Z)) :-
    nth0(3, MS, X), nth0(7, MS, Y), nth0(11, MS, Z).

% view_spec(+View, +Method, +MapFromSensor, -Spec)
view_spec(all, _, _, all) :- !.
view_spec(none, _, _, none) :- !.
view_spec(auto, Method, MS, frustum(Origin, F, R, D, H, V, Min, Max)) :-
    matrix_list(MS, L),
    sensor_origin(L, Origin),
    column(MS, 1, CX), column(MS, 2, CY), column(MS, 3, CZ),
    (   memberchk(Method, [identity, estimated_zup])
    ->  F = CX, neg(CY, R), neg(CZ, D)             % z-up sensor: x forward, y left
    ;   F = CZ, R = CX, D = CY                     % optical: z forward, x right, y down
    ),
    kb_setting(fov_h_deg, H), kb_setting(fov_v_deg, V),
    kb_setting(view_min_range, Min), kb_setting(view_max_range, Max).

neg([X,Y,Z], [NX,NY,NZ]) :- NX is -X, NY is -Y, NZ is -Z.

expected_in_view(all, _).
expected_in_view(frustum(point(OX,OY,OZ), [FX,FY,FZ], [RX,RY,RZ], [DX,DY,DZ], H, V, Min, Max),
                 point(X,Y,Z)) :-
    VX is X-OX, VY is Y-OY, VZ is Z-OZ,
    Depth is VX*FX + VY*FY + VZ*FZ,
    Depth >= Min, Depth =< Max,
    Right is VX*RX + VY*RY + VZ*RZ,
    Down is VX*DX + VY*DY + VZ*DZ,
    abs(atan2(Right, Depth)) * 180 / pi =< H / 2,
    abs(atan2(Down, Depth)) * 180 / pi =< V / 2.

                 /*******************************
                 *        APPLYING EVENTS       *
                 *******************************/

apply_event(N, Stamp, observation(MList, View, Dets, params(Gate, MA, RA))) :-
    !,
    nth0(3, MList, RX), nth0(7, MList, RY), nth0(11, MList, RZ),
    length(Dets, NDets),
    assertz(st_observation(N, [stamp(Stamp), map_from_base(MList),
                               robot(point(RX, RY, RZ)), detections(NDets), view(View)])),
    note_observation(N),
    numlist_dets(Dets, Indexed),
    findall(D-(I-Id),
            ( member(I-det(Class, _, P, _, _, _), Indexed),
              st_instance(Id, Class, _, _, _, _, _),
              current_pose(Id, P0, _),
              xy_distance(P, P0, D),
              D =< Gate
            ), Pairs0),
    keysort(Pairs0, Pairs),
    greedy_match(Pairs, [], [], Matches),
    foldl(apply_detection(N, Matches), Indexed, [], Ups1),
    findall(Id, st_instance(Id, _, _, _, _, _, _), Ids),
    pairs_values(Matches, MatchedIds0),
    pairs_values(MatchedIds0, MatchedIds),
    foldl(apply_unseen(N, View, MatchedIds, MA, RA), Ids, Ups1, Ups2),
    reverse(Ups2, Ups),
    assertz(st_update(N, Ups)).
apply_event(N, _Stamp, checkpoint(State)) :-
    !,
    clear_state,
    State = state(Is, Ps, Ss, Os, Us, Cs),
    forall(member(X, Is), assertz(X)),
    forall(member(X, Ps), assertz(X)),
    forall(member(X, Ss), assertz(X)),
    forall(member(X, Os), ( assertz(X), X = st_observation(K, _), note_observation(K) )),
    forall(member(X, Us), assertz(X)),
    forall(member(X, Cs), assertz(X)),
    debug(domus_map, 'checkpoint at event ~w restored', [N]).
apply_event(_, _, Event) :-
    print_message(warning, format("domus_map: unknown event ~q ignored", [Event])).

numlist_dets(Dets, Indexed) :-
    length(Dets, Len),
    (   Len =:= 0 -> Indexed = []
    ;   numlist(1, Len, Is), pairs_keys_values(Indexed, Is, Dets)
    ).

% greedy_match(+SortedPairs, +UsedDets, +UsedIds, -Matches): Matches = [Dist-(I-Id)], nearest first.
greedy_match([], _, _, []).
greedy_match([D-(I-Id)|Ps], UD, UI, Ms) :-
    (   ( memberchk(I, UD) ; memberchk(Id, UI) )
    ->  greedy_match(Ps, UD, UI, Ms)
    ;   Ms = [D-(I-Id)|Ms1],
        greedy_match(Ps, [I|UD], [Id|UI], Ms1)
    ).

apply_detection(N, Matches, I-det(Class, Score, P, Yaw, Surfaces, _Src), Ups0, Ups) :-
    (   memberchk(D-(I-Id), Matches)
    ->  touch(Id),
        retract(st_instance(Id, Class, _, _, First, _, _)),
        assertz(st_instance(Id, Class, Score, present, First, N, 0)),
        assertz(st_pose(Id, N, P, Yaw)),
        % A detection that saw none of the piece's surfaces (a box whose top was seen
        % edge-on, docs/recognition.md rule 26) keeps the surfaces stored before.
        (   Surfaces == [] -> true ; store_surfaces(Id, Surfaces) ),
        Ups = [updated(Id, D)|Ups0]
    ;   new_instance_id(Class, Id),
        touch(Id),
        assertz(st_instance(Id, Class, Score, present, N, N, 0)),
        assertz(st_pose(Id, N, P, Yaw)),
        store_surfaces(Id, Surfaces),
        Ups = [added(Id, Class)|Ups0]
    ).

new_instance_id(Class, Id) :-
    (   retract(st_counter(Class, K0)) -> true ; K0 = 0 ),
    K is K0 + 1,
    assertz(st_counter(Class, K)),
    format(atom(Id), '~w_~d', [Class, K]).

store_surfaces(Id, Surfaces) :-
    retractall(st_surface(_, Id, _, _)),
    foldl(store_surface(Id), Surfaces, 1, _).

store_surface(Id, surface(Role, CId, Props), K0, K) :-
    K is K0 + 1,
    (   K0 =:= 1, Role == main
    ->  SId = Id
    ;   format(atom(SId), '~w_s~d', [Id, K0])
    ),
    assertz(st_surface(SId, Id, Role, [component(CId)|Props])).

apply_unseen(N, View, Matched, MA, RA, Id, Ups0, Ups) :-
    (   memberchk(Id, Matched)
    ->  Ups = Ups0
    ;   st_instance(Id, Class, Score, Status, First, Last, Unseen0),
        Last \== N,                     % not added by this observation
        current_pose(Id, P, _),
        expected_in_view(View, P)
    ->  Unseen is Unseen0 + 1,
        touch(Id),
        (   Unseen >= RA
        ->  retractall(st_instance(Id, _, _, _, _, _, _)),
            retractall(st_pose(Id, _, _, _)),
            retractall(st_surface(_, Id, _, _)),
            Ups = [removed(Id)|Ups0]
        ;   Unseen >= MA
        ->  retract(st_instance(Id, Class, Score, Status, First, Last, Unseen0)),
            assertz(st_instance(Id, Class, Score, missing, First, Last, Unseen)),
            Ups = [missing(Id, Unseen)|Ups0]
        ;   retract(st_instance(Id, Class, Score, Status, First, Last, Unseen0)),
            assertz(st_instance(Id, Class, Score, Status, First, Last, Unseen)),
            Ups = [unseen(Id, Unseen)|Ups0]
        )
    ;   Ups = Ups0
    ).

clear_state :-
    retractall(st_instance(_, _, _, _, _, _, _)),
    retractall(st_pose(_, _, _, _)),
    retractall(st_surface(_, _, _, _)),
    retractall(st_observation(_, _)),
    retractall(st_last_observation(_)),
    retractall(st_update(_, _)),
    retractall(st_counter(_, _)),
    bump_generation,
    reset_changes.

rebuild :-
    clear_state,
    findall(S-(St-E), event(S, St, E), Es0),
    keysort(Es0, Es),
    forall(member(S-(St-E), Es), apply_event(S, St, E)),
    bump_generation,
    reset_changes.

% The change log (map_changes_since/2).  touch(Id) records that instance Id (its status, pose
% or surfaces) changes in the event being applied, which will make the next generation.  A
% reset (clear_state, rebuild, a checkpoint restored) changes everything, so the log before it
% is dropped and st_reset/1 says from which generation on the log is complete: set after the
% operation's last bump, so that a cache built from a half-done reset (a reader does not take
% the map's mutex) is never trusted.  The log keeps the last change_log_generations
% generations only.
change_log_generations(1000).

touch(Id) :-
    map_generation(G0),
    G is G0 + 1,
    assertz(st_touched(G, Id)).

reset_changes :-
    map_generation(G),
    retractall(st_touched(_, _)),
    retractall(st_reset(_)),
    assertz(st_reset(G)).

% The generation is never reset (not by map_clear/0 nor map_attach/1), so a cache keyed by it
% cannot mistake a new map for an old one.
bump_generation :-
    (   retract(st_generation(G0)) -> true ; G0 = 0 ),
    G is G0 + 1,
    assertz(st_generation(G)),
    change_log_generations(K),
    Old is G - K,
    retractall(st_touched(Old, _)).

current_state(state(Is, Ps, Ss, Os, Us, Cs)) :-
    findall(st_instance(A,B,C,D,E,F,G), st_instance(A,B,C,D,E,F,G), Is),
    findall(st_pose(A,B,C,D), st_pose(A,B,C,D), Ps),
    findall(st_surface(A,B,C,D), st_surface(A,B,C,D), Ss),
    findall(st_observation(A,B), st_observation(A,B), Os),
    findall(st_update(A,B), st_update(A,B), Us),
    findall(st_counter(A,B), st_counter(A,B), Cs).

                 /*******************************
                 *          PERSISTENCE         *
                 *******************************/

%!  map_attach(+File) is det.
%!  map_attach(+File, +Options) is det.
%
%   Makes File the map's journal: the map is rebuilt from it (an empty map
%   if File does not exist) and every later perceive/3 is appended to it.
%   An incomplete last line (a crash while writing) is moved to
%   File.partial first.  Options: sync(+Sync), `flush` (default: every
%   update is flushed to the operating system before perceive/3 returns,
%   which survives kill -9) or `close` (the file is closed after each
%   update).  Any other map file is detached first.
%
%   @error permission_error(open, source_sink, Abs) if File exists but is
%   not a regular file (a directory, a device such as /dev/zero, a FIFO),
%   or cannot be written; Abs is its absolute path.
%   @error existence_error(directory, Dir) if File's directory does not
%   exist.
%   @error domain_error(map_file, Abs) if File is not empty and is not a
%   map journal (a point cloud, a text): it is neither read nor changed.
%   @error permission_error(attach, map_journal, Abs) if another running
%   process has File attached: a journal is one process's (File.lock holds
%   its pid, and is removed by map_detach/0 or at exit; the lock of a
%   process that is gone is taken over).  Two processes appending to one
%   journal numbered their events alike and did not see each other's.
%   All are checked before anything is read, and the map attached before
%   is then left as it was.
%   @error domain_error(map_attach_option, O), domain_error(sync, S) for
%   a bad option.

map_attach(File) :-
    map_attach(File, []).

map_attach(File, Options) :-
    must_be(text, File),
    must_be(list, Options),
    forall(member(O, Options),
           (   var(O) -> instantiation_error(O)
           ;   O = sync(S) -> ( var(S) -> instantiation_error(S) ; true )
           ;   throw(error(domain_error(map_attach_option, O),
                           context(map_attach/2, "the only option is sync(flush|close)")))
           )),
    (   memberchk(sync(Sync), Options)
    ->  (   memberchk(Sync, [flush, close])
        ->  true
        ;   throw(error(domain_error(sync, Sync), context(map_attach/2, "sync is flush or close")))
        )
    ;   Sync = flush
    ),
    journal_path(File, Abs),
    check_map_file(Abs, map_attach/2),
    check_writable(Abs, map_attach/2),
    check_journal(Abs, map_attach/2),
    check_not_flocked(Abs, map_attach/2),
    with_mutex(domus_map,
               ( lock_journal(Abs, map_attach/2),
                 detach_if_attached(Abs),
                 retractall(event(_, _, _)),
                 repair_journal(Abs),
                 db_attach(Abs, [sync(Sync)]),
                 rebuild )).

detach_if_attached :-
    detach_if_attached(-).

% detach_if_attached(+Keep): the journal attached, if any, is closed, and its lock released
% unless it is Keep (about to be attached again).
detach_if_attached(Keep) :-
    (   db_attached(Old)
    ->  db_sync(close),
        db_detach,
        (   Old == Keep -> true ; unlock_journal(Old) )
    ;   true
    ).

% lock_journal(+Abs, +PI): this process holds Abs.lock (pid(P, Start)), or an error when a live
% other process does.  The lock of a process that is gone (a crash, a kill) is taken over.
lock_journal(Abs, PI) :-
    atom_concat(Abs, '.lock', Lock),
    current_prolog_flag(pid, Me),
    (   held_by_other(Abs, P)
    ->  format(string(Msg), "the map file ~w is attached by the running process ~w (lock ~w): \c
                             a journal is one process's", [Abs, P, Lock]),
        throw(error(permission_error(attach, map_journal, Abs), context(PI, Msg)))
    ;   process_start(Me, Start),
        lock_holder(Lock, Me, Start0), Start0 == Start   % ours already (not a stale lock of our pid)
    ->  true
    ;   process_start(Me, Start),
        catch(setup_call_cleanup(open(Lock, write, S),
                                 format(S, "~q.~n", [pid(Me, Start)]),
                                 close(S)),
              E,
              ( format(string(Msg), "cannot write the lock ~w of the map file ~w", [Lock, Abs]),
                E = error(_, _),
                throw(error(permission_error(open, source_sink, Lock), context(PI, Msg))) ))
    ).

% journal_path(+File, -Abs): the absolute path of journal File, a symbolic link resolved to
% its target: one journal under two names had two locks (File.lock by name), and the second
% process hung in library(persistency)'s file lock.
journal_path(File, Abs) :-
    absolute_file_name(File, Abs0),
    (   catch(read_link(Abs0, _, Target), _, fail)
    ->  absolute_file_name(Target, Abs, [relative_to(Abs0)])
    ;   Abs = Abs0
    ).

% check_not_flocked(+Abs, +PI): no process holds library(persistency)'s write lock on journal
% Abs (a hard link, another mount namespace: a lock file by name cannot see those); the attach
% would wait for it for ever.
check_not_flocked(Abs, PI) :-
    (   exists_file(Abs),
        catch(setup_call_cleanup(open(Abs, append, S, [lock(write), wait(false)]), true, close(S)),
              error(permission_error(lock, _, _), _), fail)
    ->  true
    ;   exists_file(Abs)
    ->  format(string(Msg), "the map file ~w is locked by another process (library(persistency)'s \c
                             lock): a journal is one process's", [Abs]),
        throw(error(permission_error(attach, map_journal, Abs), context(PI, Msg)))
    ;   true
    ).

% held_by_other(+Abs, -P): another process, still running, holds the lock of journal Abs.
held_by_other(Abs, P) :-
    atom_concat(Abs, '.lock', Lock),
    current_prolog_flag(pid, Me),
    lock_holder(Lock, P, Start),
    P =\= Me,
    process_alive(P, Start).

% lock_holder(+Lock, ?P, -Start): Lock names process P, started at Start (clock ticks after
% boot, /proc/P/stat; `unknown` in a lock written before the start was recorded).
lock_holder(Lock, P, Start) :-
    exists_file(Lock),
    catch(read_file_to_terms(Lock, [Term], []), _, fail),
    (   Term = pid(P0, Start) -> true ; Term = pid(P0), Start = unknown ),
    integer(P0),
    P = P0.

% process_alive(+P, +Start): process P exists (Linux: /proc/P; process_kill/2 refuses signal 0)
% and is the one that wrote the lock: a process started at another time has reused the pid
% (after a reboot, or a kill long ago) and holds nothing.
process_alive(P, Start) :-
    format(atom(Dir), '/proc/~d', [P]),
    exists_directory(Dir),
    process_start(P, Now),
    (   ( Start == unknown ; Now == unknown ) -> true
    ;   Now == Start
    ).

% process_start(+P, -Start): the start time of process P (field 22 of /proc/P/stat, after the
% command in parentheses, which may itself hold spaces and parentheses); `unknown` without /proc.
process_start(P, Start) :-
    format(atom(Stat), '/proc/~d/stat', [P]),
    (   catch(read_file_to_string(Stat, Text, []), _, fail),
        sub_string(Text, B, 1, _, ")"),
        \+ ( sub_string(Text, B1, 1, _, ")"), B1 > B ),
        B2 is B + 2,
        sub_string(Text, B2, _, 0, Rest),
        split_string(Rest, " ", "", Fields),
        nth1(20, Fields, F),         % field 22 of the whole line; Rest starts at field 3
        number_string(Start0, F)
    ->  Start = Start0
    ;   Start = unknown
    ).

unlock_journal(Abs) :-
    atom_concat(Abs, '.lock', Lock),
    current_prolog_flag(pid, Me),
    (   lock_holder(Lock, Me, _)
    ->  catch(delete_file(Lock), _, true)
    ;   true
    ).

:- at_halt(( db_attached(F) -> unlock_journal(F) ; true )).

%!  map_detach is det.
%
%   Closes the journal; the map is emptied (the file keeps it).

map_detach :-
    with_mutex(domus_map,
               ( detach_if_attached,
                 retractall(event(_, _, _)),
                 clear_state )).

%!  map_attached(-File) is semidet.
%
%   File is the attached journal.

map_attached(File) :-
    db_attached(File).

% check_map_file(+Abs, +PI): a map file that exists is a regular file.  A device (/dev/zero)
% or a FIFO would be read without end (library(persistency) reads the whole journal into
% memory), a directory cannot hold a journal; none of them must be replaced either.
% exists_file/1 is true only for regular files (and links to them).
check_map_file(Abs, PI) :-
    (   access_file(Abs, exist),
        \+ exists_file(Abs)
    ->  (   exists_directory(Abs)
        ->  format(string(Msg), "the map file ~w is a directory, not a regular file", [Abs])
        ;   format(string(Msg), "the map file ~w is not a regular file (a device or a FIFO?)", [Abs])
        ),
        throw(error(permission_error(open, source_sink, Abs), context(PI, Msg)))
    ;   true
    ).

% check_writable(+Abs, +PI): the map file can be created or appended to: its directory exists
% and it (or, when it does not exist yet, its directory) is writable.  Checked before the map
% attached before is detached, so a typo in the path leaves the map as it was.
check_writable(Abs, PI) :-
    file_directory_name(Abs, Dir),
    (   \+ exists_directory(Dir)
    ->  format(string(Msg), "the directory of the map file ~w does not exist", [Abs]),
        throw(error(existence_error(directory, Dir), context(PI, Msg)))
    ;   access_file(Abs, write)
    ->  true
    ;   format(string(Msg), "the map file ~w cannot be written", [Abs]),
        throw(error(permission_error(open, source_sink, Abs), context(PI, Msg)))
    ).

% check_journal(+Abs, +PI): a map file that exists and is not empty is a journal of this
% module: its complete lines are created(Time), then assert(event(Seq, Stamp, Event)) with an
% Event perceive/3 or map_compact/0 writes, or retractall(event(...), Count) (map_clear/0).
% An incomplete last line is allowed (repair_journal/1 moves it aside).  Anything else (a
% point cloud, a text, another program's database) is refused before it is read, truncated or
% replaced, and the map attached before is left as it was.
check_journal(Abs, PI) :-
    (   exists_file(Abs),
        size_file(Abs, Size),
        Size > 0
    ->  setup_call_cleanup(open(Abs, read, In, [encoding(utf8)]),
                           journal_fault(In, 1, Fault),
                           close(In)),
        (   Fault == none
        ->  true
        ;   format(string(Msg), "~w is not a Domus map journal: ~w", [Abs, Fault]),
            throw(error(domain_error(map_file, Abs), context(PI, Msg)))
        )
    ;   true
    ).

journal_fault(In, N, Fault) :-
    read_line_to_string(In, Line),
    (   Line == end_of_file
    ->  ( N == 1 -> Fault = "it holds no term" ; Fault = none )
    ;   catch(term_string(T, Line), _, fail),
        sub_string(Line, _, 1, 0, ".")
    ->  (   journal_term(N, T)
        ->  N1 is N + 1,
            journal_fault(In, N1, Fault)
        ;   N == 1
        ->  Fault = "its first line is not created(Time)"
        ;   format(string(Fault), "line ~d is no map event", [N])
        )
    ;   at_end_of_stream(In), N > 1
    ->  Fault = none                               % an incomplete last line
    ;   format(string(Fault), "line ~d is not a complete term", [N])
    ).

journal_term(1, created(T)) :- !, number(T).
journal_term(N, assert(event(Seq, Stamp, E))) :-
    N > 1, integer(Seq), number(Stamp), nonvar(E),
    ( E = observation(_, _, _, _) ; E = checkpoint(_) ), !.
journal_term(N, retractall(event(_, _, _), Count)) :-
    N > 1, integer(Count).

% repair_journal(+File): if the last term of File is incomplete (a crash in the middle of a
% write), truncate File to the end of the last complete term and save the rest in
% File.partial.  Terms are one per line, as library(persistency) writes them.
repair_journal(File) :-
    (   exists_file(File)
    ->  good_prefix(File, Good, Size),
        (   Good < Size
        ->  atom_concat(File, '.partial', Partial),
            atom_concat(File, '.repair', Tmp),
            setup_call_cleanup(open(File, read, In, [type(binary)]),
                               ( setup_call_cleanup(open(Tmp, write, Out, [type(binary)]),
                                                    copy_stream_data(In, Out, Good),
                                                    close(Out)),
                                 setup_call_cleanup(open(Partial, write, P, [type(binary)]),
                                                    copy_stream_data(In, P),
                                                    close(P)) ),
                               close(In)),
            rename_file(Tmp, File),
            print_message(warning,
                          format("domus_map: ~w ended in an incomplete update (~d bytes), moved to ~w",
                                 [File, Size-Good, Partial]))
        ;   true
        )
    ;   true
    ).

% good_prefix(+File, -GoodBytes, -SizeBytes): bytes up to the end of the last complete line
% holding a complete term.
good_prefix(File, Good, Size) :-
    size_file(File, Size),
    setup_call_cleanup(open(File, read, In, [encoding(utf8)]),
                       good_lines(In, 0, Good),
                       close(In)).

good_lines(In, Good0, Good) :-
    read_line_to_string(In, Line),
    (   Line == end_of_file
    ->  Good = Good0
    ;   catch(term_string(_, Line), _, fail),
        sub_string(Line, _, 1, 0, ".")
    ->  line_end_bytes(In, Good1),
        (   Good1 =< Good0
        ->  Good = Good0
        ;   good_lines(In, Good1, Good)
        )
    ;   Good = Good0
    ).

% The byte offset after the line just read; a last line without a newline is incomplete.
line_end_bytes(In, Bytes) :-
    stream_property(In, position(Pos)),
    stream_position_data(byte_count, Pos, B),
    (   B > 0,
        peek_last_newline(In, B)
    ->  Bytes = B
    ;   Bytes = -1
    ).

peek_last_newline(In, B) :-
    stream_property(In, file_name(F)),
    setup_call_cleanup(open(F, read, S, [type(binary)]),
                       ( B1 is B - 1, seek(S, B1, bof, _), get_byte(S, C) ),
                       close(S)),
    C =:= 0'\n.

%!  map_clear is det.
%
%   Empties the map (and its journal, if one is attached).

map_clear :-
    with_mutex(domus_map,
               ( (   db_attached(_)
                 ->  retractall_event(_, _, _),
                     db_sync(gc(always))
                 ;   retractall(event(_, _, _))
                 ),
                 clear_state )).

%!  map_compact is det.
%
%   Replaces the events by one checkpoint of the current map (the pose
%   histories are kept) and rewrites the journal.

map_compact :-
    with_mutex(domus_map,
               ( current_state(State),
                 (   aggregate_all(max(S), event(S, _, _), Seq) -> true ; Seq = 0 ),
                 get_time(Now),
                 (   db_attached(_)
                 ->  retractall_event(_, _, _),
                     assert_event(Seq, Now, checkpoint(State)),
                     db_sync(gc(always))
                 ;   retractall(event(_, _, _)),
                     assertz(event(Seq, Now, checkpoint(State)))
                 ) )).

%!  map_snapshot(+File) is det.
%
%   Writes the current map to File as a journal of one checkpoint, which
%   map_attach/1 can open (in this or another process).
%
%   @error permission_error(open, source_sink, Abs) if File exists but is
%   not a regular file (a directory or a device, which the snapshot would
%   replace) or cannot be written; Abs is its absolute path.
%   @error existence_error(directory, Dir) if File's directory does not
%   exist.
%   @error domain_error(map_file, Abs) if File exists, is not empty and is
%   not a map journal: a snapshot replaces only a journal.
%   @error permission_error(replace, map_journal, Abs) if File is a journal
%   attached, by this process (map_compact/0 rewrites that one) or by another
%   running one: replacing it would lose the events written to it after.

map_snapshot(File) :-
    must_be(text, File),
    absolute_file_name(File, Abs),
    (   db_attached(Abs)
    ->  format(string(Msg), "~w is the journal this process has attached: map_compact/0 rewrites \c
                             it, a snapshot goes to another file", [Abs]),
        throw(error(permission_error(replace, map_journal, Abs), context(map_snapshot/1, Msg)))
    ;   held_by_other(Abs, P)
    ->  format(string(Msg), "~w is attached by the running process ~w: replacing it would lose \c
                             what that process writes", [Abs, P]),
        throw(error(permission_error(replace, map_journal, Abs), context(map_snapshot/1, Msg)))
    ;   true
    ),
    check_map_file(Abs, map_snapshot/1),
    check_writable(Abs, map_snapshot/1),
    check_journal(Abs, map_snapshot/1),
    with_mutex(domus_map, current_state(State)),
    (   aggregate_all(max(S), event(S, _, _), Seq) -> true ; Seq = 0 ),
    get_time(Now),
    atom_concat(File, '.tmp', Tmp),
    setup_call_cleanup(open(Tmp, write, Out, [encoding(utf8)]),
                       ( format(Out, '~q.~n', [created(Now)]),
                         format(Out, '~q.~n', [assert(event(Seq, Now, checkpoint(State)))]) ),
                       close(Out)),
    rename_file(Tmp, File).

                 /*******************************
                 *           READING            *
                 *******************************/

%!  map_instance(?Id, ?Class, ?Status) is nondet.
%
%   Id is a furniture instance of the map, of Class, Status `present` or
%   `missing`.

map_instance(Id, Class, Status) :-
    st_instance(Id, Class, _, Status, _, _, _).

%!  map_instance_property(?Id, ?Property) is nondet.
%
%   Properties of an instance: class(C), status(S), score(Score) (of the
%   latest detection), first_seen(N), last_seen(N) (observation numbers),
%   unseen(K) (observations since, expected in view), pose(Point, Yaw)
%   (current, map frame, metres and radians), observations(K) (how many
%   times it was seen).

map_instance_property(Id, Prop) :-
    st_instance(Id, Class, Score, Status, First, Last, Unseen),
    (   Prop = class(Class)
    ;   Prop = status(Status)
    ;   Prop = score(Score)
    ;   Prop = first_seen(First)
    ;   Prop = last_seen(Last)
    ;   Prop = unseen(Unseen)
    ;   Prop = pose(P, Yaw), current_pose(Id, P, Yaw)
    ;   Prop = observations(K), aggregate_all(count, st_pose(Id, _, _, _), K)
    ).

%!  map_pose(?Id, -Point, -Yaw) is nondet.
%
%   The current pose of instance Id: point(X,Y,Z) of its main plane's
%   centre in the map frame [m] and its yaw [rad].

map_pose(Id, P, Yaw) :-
    st_instance(Id, _, _, _, _, _, _),
    current_pose(Id, P, Yaw).

current_pose(Id, P, Yaw) :-
    findall(N-(P0-Y0), st_pose(Id, N, P0, Y0), L),
    L \== [],
    last(L, _-(P-Yaw)).

%!  map_pose_history(?Id, -Poses) is nondet.
%
%   Poses is the list pose(Obs, Point, Yaw) of instance Id, oldest first.

map_pose_history(Id, Poses) :-
    st_instance(Id, _, _, _, _, _, _),
    findall(pose(N, P, Y), st_pose(Id, N, P, Y), Poses).

%!  map_surface(?Surface, ?Instance, -Properties) is nondet.
%
%   Surface is a horizontal surface of furniture instance Instance (the
%   main surface has the instance's id, others Instance_sK).  Properties
%   (map frame): role(Role) (the part role of the class's main part, asked
%   of the ontology now; `main` when the ontology gives none, `other` for a
%   horizontal that is not the main one), component(CId) (in the latest
%   scene), height(Z), height_dev(D), area(A), tilt_deg(T), center(P),
%   normal(NX,NY,NZ), polygon(XYs), range(R) (from the sensor),
%   observation(N), and occupancy(Grid) when the cloud was given.

map_surface(S, I, [role(Role), observation(N)|Props]) :-
    st_surface(S, I, Which, Props),
    st_instance(I, Class, _, _, _, N, _),
    surface_role(Which, Class, Role).

% The role is asked of the ontology when the map is read, so that a class declared after the
% observation (kb_load_ontology/1) takes effect at once.
surface_role(main, Class, Role) :-
    (   kb_main_role(Class, R) -> Role = R ; Role = main ).
surface_role(other, _, other).

%!  map_observation(?N, -Properties) is nondet.
%
%   Observation N: stamp(T), map_from_base(L16), robot(Point),
%   detections(K) (how many pieces of furniture), view(View).

map_observation(N, Props) :-
    st_observation(N, Props).

%!  map_last_observation(-N) is semidet.

map_last_observation(N) :-
    st_last_observation(N).

% note_observation(+N): st_observation(N, _) was stored; keeps the greatest N, so that the
% latest observation (the robot's position, asked by every place_for/4) is found at once.
note_observation(N) :-
    (   st_last_observation(M), M >= N
    ->  true
    ;   retractall(st_last_observation(_)),
        assertz(st_last_observation(N))
    ).

%!  map_updates(?N, -Updates) is nondet.
%
%   What observation N changed: added(Id, Class), updated(Id, DistanceM)
%   (matched; DistanceM how far its position moved), unseen(Id, K),
%   missing(Id, K), removed(Id).

map_updates(N, Updates) :-
    st_update(N, Updates).

%!  map_robot_position(-Point) is semidet.
%
%   The robot's base position at the latest observation (map frame).

map_robot_position(P) :-
    map_last_observation(N),
    st_observation(N, Props),
    memberchk(robot(P), Props).

%!  map_generation(-Generation) is det.
%
%   Generation is an integer that changes whenever the map does (every
%   perceive/3, map_clear/0, map_attach/1, map_detach/0, a checkpoint
%   restored) and never repeats within a process: the queries
%   (domus_queries) key their caches by it.

map_generation(G) :-
    (   st_generation(G0) -> G = G0 ; G = 0 ).

%!  map_changes_since(+Generation, -Instances) is semidet.
%
%   Instances (a sorted list of instance ids) are those whose status,
%   pose or surfaces changed since the map had Generation (see
%   map_generation/1): added, matched again, unseen, missing or removed.
%   Fails when that cannot be told: the whole map changed since
%   (map_clear/0, map_attach/1, map_detach/0, a checkpoint restored), or
%   Generation is older than the last 1,000 generations, or not one of
%   this process.  A cache keyed by generations (place_for/4's) then
%   starts again; otherwise it needs to look at Instances only.

map_changes_since(G0, Instances) :-
    must_be(integer, G0),
    G0 >= 0,                            % generations count from 0: a negative one never was
    map_generation(G),
    G0 =< G,
    (   st_reset(R) -> R =< G0 ; true ),
    change_log_generations(K),
    G - G0 < K,
    G1 is G0 + 1,
    findall(I, ( between(G1, G, Gi), st_touched(Gi, I) ), Is),
    sort(Is, Instances).

                 /*******************************
                 *   HOOKS OF THE EMBEDDING     *
                 *******************************/

% The embedded knowledge base (libdomus_kb, `domus ask`, the service) hands a map file and
% clouds to the world map through these hooks.

:- multifile domus_embed:load_map/1.
:- dynamic domus_embed:load_map/1.
domus_embed:load_map(File) :-
    map_attach(File).

:- multifile domus_serve:perceive/2, domus_serve:perceive/3.
:- dynamic domus_serve:perceive/2, domus_serve:perceive/3.
domus_serve:perceive(File, MapFromBase) :-
    domus_serve:perceive(File, MapFromBase, [load([]), scene([])]).
% Options: load(LoadOptions) of domus_load_cloud/3 (a depth PNG's intrinsics and encoding),
% scene(SceneOptions) of domus_scene/3 (camera_height, pitch, frame).
domus_serve:perceive(File, MapFromBase, Options) :-
    map_from_base_matrix(MapFromBase, perceive_cloud/3, _),    % before reading the cloud
    memberchk(load(LoadOptions), Options),
    memberchk(scene(SceneOptions), Options),
    domus_load_cloud(File, Cloud, LoadOptions),
    perceive_cloud(Cloud, MapFromBase, [scene(SceneOptions)]).

                 /*******************************
                 *           GEOMETRY           *
                 *******************************/

% map_from_base_matrix(+MapFromBase, +PI, -Rows): the robot's pose map <- base, checked
% (check_pose/3, it keeps z up and the floor at z = 0), as a 4x4 list of rows.  Both frames
% have the floor at z = 0, so the z translation is no more than drift (a 3D SLAM's, at most
% the setting max_floor_offset, 0.05 m), taken as 0: heights are the heights above the floor
% that the scene measured.  More is a pose of another frame (base_link above the floor),
% which moved every height of the map with it and lost every table and seat to the queries'
% height tests.
map_from_base_matrix(T, PI, M) :-
    check_pose(map_from_base, T, PI),
    (   T == identity
    ->  identity(M)
    ;   matrix_list(M0, T),
        column(M0, 3, [_, _, Zz]),
        (   Zz > 0.999
        ->  true
        ;   throw(error(domain_error(map_from_base, T),
                        context(PI, "the map <- base transform must keep z up")))
        ),
        M0 = [R1, R2, [R31, R32, R33, Tz], R4],
        kb_setting(max_floor_offset, Max),
        (   abs(Tz) =< Max
        ->  M = [R1, R2, [R31, R32, R33, 0.0], R4]
        ;   format(string(Msg), "the map <- base transform must keep the floor at z = 0 (both \c
                                 frames have it there): its z translation is ~w m, beyond \c
                                 +-~w m; give the pose of the robot's footprint on the floor \c
                                 (base_footprint), not of a frame above it", [Tz, Max]),
            throw(error(domain_error(map_from_base, T), context(PI, Msg)))
        )
    ).

% check_pose(+What, +T, +PI): T is a pose the map may use: a rigid motion given as 16
% numbers, row-major (or `identity`, for What = map_from_base).  What is map_from_base
% (perceive/3's MapFromBase) or scene_transform (the sensor -> base transform of the scene of
% a recognition).  The one check of every transform the map accepts: a transform that scales
% or shears would give wrong positions, areas and distances to every later query, and a
% non-finite or huge number would fail in arithmetic after the event is in the journal.
check_pose(What, T, PI) :-
    pose_text(What, Text),
    (   var(T)
    ->  instantiation_error(T)
    ;   T == identity, What == map_from_base
    ->  true
    ;   atom(T), What == map_from_base
    ->  format(string(Msg), "~w is identity or 16 numbers, row-major", [Text]),
        throw(error(domain_error(map_from_base, T), context(PI, Msg)))
    ;   is_list(T)
    ->  true
    ;   '$skip_list'(_, T, Tail), var(Tail)
    ->  instantiation_error(T)
    ;   format(string(Msg), "~w is 16 numbers, row-major", [Text]),
        throw(error(type_error(list, T), context(PI, Msg)))
    ),
    (   T == identity
    ->  true
    ;   member(X, T), var(X)
    ->  instantiation_error(X)
    ;   member(X, T), \+ number(X)
    ->  format(string(Msg), "~w is 16 numbers, row-major", [Text]),
        throw(error(type_error(number, X), context(PI, Msg)))
    ;   \+ length(T, 16)
    ->  format(string(Msg), "~w is 16 numbers (a 4x4 matrix, row-major)", [Text]),
        (   What == map_from_base -> Domain = map_from_base ; Domain = rigid_transform ),
        throw(error(domain_error(Domain, T), context(PI, Msg)))
    ;   rigid_fault(T, Fault)
    ->  format(string(Msg), "~w must be a rigid motion: ~w", [Text, Fault]),
        throw(error(domain_error(rigid_transform, T), context(PI, Msg)))
    ;   true
    ).

pose_text(map_from_base, "the map <- base transform (MapFromBase)").
pose_text(scene_transform, "the scene's sensor -> base transform").

% rigid_fault(+L16, -Fault): L16 (16 numbers) is not a rigid motion, Fault says why.  The
% tolerances are those of the C++ core's check of a given sensor -> base transform
% (foreign/src/core/pipeline.cpp, check_rigid): orthonormal within 1e-3, last row within 1e-6.
% Every test is made on bounded numbers, so none of them can overflow.
rigid_fault(L, Fault) :-
    L = [R11,R12,R13,T1, R21,R22,R23,T2, R31,R32,R33,T3, L1,L2,L3,L4],
    (   member(X, L), \+ finite_number(X)
    ->  Fault = "a number is not finite"
    ;   \+ ( abs(L1) =< 1.0e-6, abs(L2) =< 1.0e-6, abs(L3) =< 1.0e-6, abs(L4 - 1) =< 1.0e-6 )
    ->  Fault = "its last row is not 0 0 0 1"
    ;   member(X, [R11,R12,R13,R21,R22,R23,R31,R32,R33]), abs(X) > 1.01
    ->  Fault = "its 3x3 part is not a rotation (orthonormal, determinant +1)"
    ;   Cols = [[R11,R21,R31], [R12,R22,R32], [R13,R23,R33]],
        \+ orthonormal(Cols, 1.0e-3)
    ->  Fault = "its 3x3 part is not a rotation (orthonormal, determinant +1)"
    ;   Det is R11*(R22*R33 - R23*R32) - R12*(R21*R33 - R23*R31) + R13*(R21*R32 - R22*R31),
        Det =< 0
    ->  Fault = "its 3x3 part is a reflection (determinant -1), not a rotation"
    ;   member(X, [T1, T2, T3]), abs(X) > 1.0e6
    ->  Fault = "its translation is beyond 1e6 m"
    ;   fail
    ).

finite_number(X) :-
    number(X),
    X =:= X,                    % not NaN
    abs(X) =\= inf.

% orthonormal(+Columns, +Tol): the columns' dot products are those of the identity within Tol.
orthonormal(Cols, Tol) :-
    forall(( nth1(I, Cols, A), nth1(J, Cols, B) ),
           (   dot(A, B, D),
               ( I =:= J -> E = 1.0 ; E = 0.0 ),
               abs(D - E) =< Tol
           )).

identity([[1.0,0.0,0.0,0.0],[0.0,1.0,0.0,0.0],[0.0,0.0,1.0,0.0],[0.0,0.0,0.0,1.0]]).

% matrix_list(?Rows, ?L16)
matrix_list([[A,B,C,D],[E,F,G,H],[I,J,K,L],[M,N,O,P]], [A,B,C,D,E,F,G,H,I,J,K,L,M,N,O,P]).

mat_mul(A, B, C) :-
    transpose4(B, BT),
    maplist(row_times(BT), A, C).
row_times(BT, Row, Out) :-
    maplist(dot(Row), BT, Out).
dot(A, B, D) :-
    foldl([X,Y,S0,S]>>(S is S0 + X*Y), A, B, 0.0, D).
transpose4([[A,B,C,D],[E,F,G,H],[I,J,K,L],[M,N,O,P]],
           [[A,E,I,M],[B,F,J,N],[C,G,K,O],[D,H,L,P]]).

% column(+Rows, +K, -[X,Y,Z]): the first three entries of column K (1-based).
column(M, K, [X, Y, Z]) :-
    M = [R1, R2, R3|_],
    nth1(K, R1, X), nth1(K, R2, Y), nth1(K, R3, Z).

transform_point(M, point(X, Y, Z), point(X1, Y1, Z1)) :-
    M = [[A,B,C,D],[E,F,G,H],[I,J,K,L]|_],
    X1 is A*X + B*Y + C*Z + D,
    Y1 is E*X + F*Y + G*Z + H,
    Z1 is I*X + J*Y + K*Z + L.

transform_xy(M, X-Y, X1-Y1) :-
    M = [[A,B,_,D],[E,F,_,H]|_],
    X1 is A*X + B*Y + D,
    Y1 is E*X + F*Y + H.

rotate(M, [X, Y, Z], [X1, Y1, Z1]) :-
    M = [[A,B,C,_],[E,F,G,_],[I,J,K,_]|_],
    X1 is A*X + B*Y + C*Z,
    Y1 is E*X + F*Y + G*Z,
    Z1 is I*X + J*Y + K*Z.

matrix_yaw([[A,_,_,_],[E,_,_,_]|_], Yaw) :-
    Yaw is atan2(E, A).

xy_distance(point(X0, Y0, _), point(X1, Y1, _), D) :-
    D is sqrt((X0-X1)**2 + (Y0-Y1)**2).

point_distance(point(X0, Y0, Z0), point(X1, Y1, Z1), D) :-
    D is sqrt((X0-X1)**2 + (Y0-Y1)**2 + (Z0-Z1)**2).
