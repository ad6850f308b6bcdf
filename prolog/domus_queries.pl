:- module(domus_queries,
          [ place_for/3,                % +Object, -Surface, -Point
            place_for/4,                % +Object, -Surface, -Point, +Options
            supporting_surface/1,       % ?Surface
            supporting_surface/2,       % ?Surface, +Options
            can_sit/3,                  % +Agent, -Furniture, -Point
            can_lie/3,                  % +Agent, -Furniture, -Point
            free_surface/2,             % ?Surface, -FreeAreaM2
            stands_on/2,                % ?Surface, -Thing
            furniture_near/4,           % +Point, +RadiusM, -Instance, -DistanceM
            furniture_in_region/2,      % +Region, -Instance
            explain/1,                  % :Goal
            explain/2,                  % +Goal, -Explanation
            explainable_goal/1,         % +Goal
            explanation_lines/2,        % +Explanation, -Lines
            surface_flatness/2          % +Surface, -FlatDevM
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).
:- use_module(library(domus)).
:- use_module(library(domus_kb)).
:- use_module(library(domus_map)).
:- use_module(library(semweb/rdf_db), [rdf_generation/1]).

/** <module> Domus queries: what a robot asks of its world map

Rules over the map (domus_map) and the ontology (domus_kb).  All points are
in the map frame, metres.  The rules never name a furniture class: what a
class affords, what its main part is and whether that part is soft come
from the ontology (kb_class_affords/3, kb_main_role/2, kb_soft_role/1).

```
?- place_for(glass, Surface, Point).
Surface = dining_table_1, Point = point(1.02, 0.31, 0.75) ;
...
?- explain(place_for(glass, S, P)).
```

Every query has a runnable example in queries/.  Each answer of the
queries below can be justified with explain/2, which gives the facts (map
instances and observations), the ontology statements, the rule and the
measurements with the thresholds they were compared to.
*/

                 /*******************************
                 *     SUPPORTING SURFACES      *
                 *******************************/

%!  supporting_surface(?Surface) is nondet.
%!  supporting_surface(?Surface, +Options) is nondet.
%
%   Surface (a map surface, see map_surface/3) is a supporting surface:
%   something can be put on it (cad-decomposition paper, VII.C).  It is
%
%     - horizontal: its normal is within max_tilt_deg (10) of vertical;
%     - flat: its height deviation, less the depth noise expected at its
%       range from the sensor, is at most max_flat_dev [m] (a table or a
%       chest top is flat, a bed or a couch cushion is not);
%     - not a soft part per the ontology (kb_soft_role/1: mattress,
%       cushion), whatever its measured flatness;
%     - a supporting surface per the ontology: the instance's class affords
%       `supporting` (kb_class_affords/3: its main part's role, a table's
%       or a chest's top, has that affordance).  A chair's seat is flat and
%       rigid but affords only sitting, so it is not offered; a
%       non-main horizontal of a class that affords supporting (a table's
%       lower board) is;
%     - within reach: reach_min =< height =< reach_max [m];
%     - of a present (not missing) instance.
%
%   Furniture whose class the ontology says nothing about (no main part
%   stated: recognition's `unknown`, or a class not declared) is not
%   offered, because what it is - a stool, a radiator cover, a box - is
%   not known; with the option unrecognised(true) (or the setting
%   unrecognised) its surfaces are judged on their measurements alone.
%
%   Options override the settings of the same name (kb_setting/2):
%   max_tilt_deg(D), max_flat_dev(M), reach(Min, Max), unrecognised(Bool).
%
%   @error domain_error(query_option, O) for an unknown option (also
%   place_for/4's clutter_margin(M) and edge_margin(M)); the errors
%   of kb_check_setting/3 (with this predicate as context) for a value
%   out of the setting's range.
%   @error domain_error(reach, reach(Min, Max)) unless Min < Max.

supporting_surface(S) :-
    supporting_surface(S, []).

supporting_surface(S, Options) :-
    in_context(supporting_surface/2, [], query_options(Options, supporting_surface/2, Q)),
    supporting_why(S, Q, _).

supporting_why(S, Q, Why) :-
    map_surface(S, I, Props),
    map_instance(I, Class, present),
    memberchk(role(Role), Props),
    memberchk(tilt_deg(Tilt), Props),
    memberchk(height(H), Props),
    memberchk(observation(N), Props),
    q(Q, max_tilt_deg, MaxTilt),
    Tilt =< MaxTilt,
    surface_flat_dev(Props, FlatDev, Dev, Noise),
    q(Q, max_flat_dev, MaxFlat),
    FlatDev =< MaxFlat,
    \+ kb_soft_role(Role),
    q(Q, reach, reach(RMin, RMax)),
    H >= RMin, H =< RMax,
    q(Q, unrecognised, Unrec),
    supporting_affordance(Class, Unrec, Aff),
    Why = [ rule(supporting_surface/2),
            fact(map_instance(I, Class, present)),
            fact(observation(N)),
            fact(surface_role(S, Role)),
            ontology(not_soft(Role))
          | Rest ],
    append(Aff,
           [ measured(tilt_deg(Tilt), at_most(MaxTilt)),
             measured(flat_dev(FlatDev), at_most(MaxFlat),
                      from(height_dev(Dev), sensor_noise(Noise))),
             measured(height(H), within(RMin, RMax))
           ], Rest).

% supporting_affordance(+Class, +Unrecognised, -Why): the ontology says furniture of Class
% affords supporting; or it states no main part for Class at all (nothing is known of what it
% is) and unrecognised(true) was asked for.  A class with a main part that does not afford
% supporting (a chair's seat, a bed's mattress) fails.
supporting_affordance(Class, Unrec, Why) :-
    (   kb_class_affords(Class, supporting, Via)
    ->  Why = [ontology(affords(Class, supporting, Via))]
    ;   \+ kb_main_role(Class, _),
        Unrec == true
    ->  Why = [ontology(no_main_part_stated(Class)), option(unrecognised(true))]
    ).

%!  surface_flatness(+Surface, -FlatDevM) is semidet.
%
%   FlatDevM is the height deviation of Surface less the depth noise of
%   the sensor at its range [m]: sqrt(max(0, dev^2 - sigma(r)^2)), with
%   sigma(r) = 0.0012 + 0.0019 (r - 0.4)^2 the axial noise of a Kinect-type
%   sensor at range r [m] (Nguyen, Izadi and Lovell 2012).

surface_flatness(S, FlatDev) :-
    map_surface(S, _, Props),
    surface_flat_dev(Props, FlatDev, _, _).

surface_flat_dev(Props, FlatDev, Dev, Noise) :-
    memberchk(height_dev(Dev), Props),
    (   memberchk(range(R), Props) -> true ; R = 0.4 ),
    Noise is 0.0012 + 0.0019 * (max(R, 0.4) - 0.4)**2,
    FlatDev is sqrt(max(0.0, Dev*Dev - Noise*Noise)).

                 /*******************************
                 *          PLACE FOR           *
                 *******************************/

%!  place_for(+Object, -Surface, -Point) is nondet.
%!  place_for(+Object, -Surface, -Point, +Options) is nondet.
%
%   "Where can I put Object?"  Surface is a supporting surface
%   (supporting_surface/2) with a free spot for Object's footprint
%   (object_footprint/2): a disc of the footprint's radius, clutter_margin
%   away from anything standing on the surface (points 1-30 cm above it)
%   and from the parts of the surface not seen, and edge_margin away from
%   its edge.  Point = point(X,Y,Z) is the spot's centre on the surface
%   (map frame), the spot deepest inside the free region of that surface.
%   Only surfaces perceived with their cloud have free-space information.
%
%   Answers come best first (equal scores in the order the surfaces were
%   stored in the map), by the score
%   0.3 * flatness + 0.4 * free area + 0.3 * nearness, where flatness =
%   1 - flat_dev/max_flat_dev, free area = min(1, A/0.5 m^2) with A the
%   area where the object's centre fits, and nearness = 1/(1 + d), d the
%   distance from the robot's latest position [m].
%
%   Options: those of supporting_surface/2 and clutter_margin(M),
%   edge_margin(M) [m].
%
%   @error existence_error(object_footprint, Object) for an object with no
%   footprint.
%   @error as supporting_surface/2 for the options.

place_for(Object, Surface, Point) :-
    place_for(Object, Surface, Point, []).

place_for(Object, Surface, Point, Options) :-
    in_context(place_for/4, [object_radius/2],
               ( query_options(Options, place_for/4, Q), object_radius(Object, R) )),
    ranked_places(R, Q, Ranked),
    member(_-(Surface-Point), Ranked).

% ranked_places(+RadiusM, +Q, -Ranked): Ranked = [Score-(Surface-Point)], best first (equal
% scores: the surface kept first in the place index), for an object of footprint radius
% RadiusM, ranked from the place index (place_index/5) for the robot's latest position.
ranked_places(R, Q, Ranked) :-
    rdf_generation(RG),
    robot_prefer(Prefer),
    with_mutex(domus_place_index,
               (   current_place_index(R, Q, RG, Index),
                   domus:'$domus_place_rank'(Index, Prefer, place_for/4, Ranked)
               )).

% The place index of (RadiusM, Q): a C++ domus::PlaceIndex ('$domus_place_index_new'/3)
% holding, per supporting surface, everything of its score and spot that does not depend on
% where the robot is: its flatness, plane and free region (the deepest free cells).  Ranking
% from it ('$domus_place_rank'/4) is one pass in C++: no distance transform, so a robot that
% moved costs no more than one that did not.  The index is kept for the ontology's generation
% and brought up to the map's by putting again only the instances map_changes_since/2 names;
% when that cannot be told (the map was cleared or attached), it is built anew.
:- dynamic place_index/5.               % RadiusM, Q, RdfGeneration, MapGeneration, Index

current_place_index(R, Q, RG, Index) :-
    map_generation(MG),
    (   place_index(R, Q, RG, G0, Index0),
        map_changes_since(G0, Changed)
    ->  Index = Index0,
        forall(member(I, Changed), index_instance(Index, R, Q, I)),
        (   G0 == MG
        ->  true
        ;   retractall(place_index(R, Q, RG, G0, _)),
            assertz(place_index(R, Q, RG, MG, Index))
        )
    ;   retractall(place_index(R, Q, _, _, _)),
        forall(( place_index(R1, Q1, RG1, _, _), RG1 \== RG ),
               retractall(place_index(R1, Q1, RG1, _, _))),
        place_weights(W),
        domus:'$domus_place_index_new'(W, place_for/4, Index),
        forall(map_surface(S, I, Props), index_surface(Index, R, Q, S, I, Props)),
        assertz(place_index(R, Q, RG, MG, Index))
    ).

index_instance(Index, R, Q, I) :-
    domus:'$domus_place_index_remove'(Index, I, place_for/4, _),
    forall(map_surface(S, I, Props), index_surface(Index, R, Q, S, I, Props)).

% index_surface(+Index, +RadiusM, +Q, +S, +I, +Props): keeps S in Index when it is a
% supporting surface for the query (the tests of supporting_why/3, the cheap ones and those
% that reject most surfaces - what the class affords - first) and the object fits on it.
index_surface(Index, R, Q, S, I, Props) :-
    (   q(Q, max_tilt_deg, MaxTilt),
        q(Q, max_flat_dev, MaxFlat),
        q(Q, reach, reach(RMin, RMax)),
        q(Q, unrecognised, Unrec),
        q(Q, clutter_margin, CM),
        q(Q, edge_margin, EM),
        map_instance(I, Class, present),
        supporting_affordance(Class, Unrec, _),
        memberchk(tilt_deg(Tilt), Props),
        Tilt =< MaxTilt,
        memberchk(height(H), Props),
        H >= RMin, H =< RMax,
        memberchk(occupancy(Grid), Props),
        surface_flat_dev(Props, FlatDev, _, _),
        FlatDev =< MaxFlat,
        memberchk(role(Role), Props),
        \+ kb_soft_role(Role),
        flatness_term(FlatDev, MaxFlat, Flat),
        memberchk(center(point(CX, CY, CZ)), Props),
        memberchk(normal(NX, NY, NZ), Props),
        domus:'$domus_place_index_put'(Index, S, I, Flat,
                                       plane(point(CX, CY, CZ), normal(NX, NY, NZ)), Grid,
                                       fit(R, CM, EM), place_for/4)
    ->  true
    ;   true
    ).

% robot_prefer(-Prefer): point(X, Y), the robot's latest position, or none.
robot_prefer(Prefer) :-
    (   map_robot_position(point(RX, RY, _)) -> Prefer = point(RX, RY) ; Prefer = none ).

% place_weights(-Weights): the score's weights(Flatness, FreeArea, FullAreaM2, Nearness), as
% place_for/4 documents them; the place index (C++) and place_score_/12 (explain) both use it.
place_weights(weights(0.3, 0.4, 0.5, 0.3)).

flatness_term(FlatDev, MaxFlat, Flat) :-
    (   MaxFlat > 0 -> Flat is 1 - FlatDev / MaxFlat ; Flat = 1.0 ).

place_score_(Props, X, Y, Z, Area, Prefer, Q, Flat, AreaTerm, Near, Dist, Score) :-
    place_weights(weights(WF, WA, FullArea, WN)),
    plane_z(Props, X, Y, Z),
    surface_flat_dev(Props, FlatDev, _, _),
    q(Q, max_flat_dev, MaxFlat),
    flatness_term(FlatDev, MaxFlat, Flat),
    AreaTerm is min(1.0, Area / FullArea),
    (   Prefer = point(PX, PY)
    ->  Dist is sqrt((X-PX)*(X-PX) + (Y-PY)*(Y-PY))
    ;   Dist = 0.0
    ),
    Near is 1 / (1 + Dist),
    Score is WF * Flat + WA * AreaTerm + WN * Near.

% surface_free_spot(+S, +Grid, +RadiusM, +ClutterM, +EdgeM, +Prefer, -Spot): domus_free_spot/4
% of surface S's occupancy grid, kept (free_spot_memo/4) for the grid (its variant_sha1/2
% hash: a surface perceived anew, or another map's surface of the same name, has another
% grid) and the parameters, for explain/2 (the ranking uses the place index): explaining the
% answers of one question costs one distance transform per surface.  Per surface only the
% latest grid and robot position are kept.  Fails (and is remembered to fail) when the object
% does not fit.
:- dynamic free_spot_memo/4.            % Surface, GridHash, key(R, CM, EM, Prefer), Spot|none

surface_free_spot(S, Grid, R, CM, EM, Prefer, Spot) :-
    variant_sha1(Grid, Hash),
    Key = key(R, CM, EM, Prefer),
    (   free_spot_memo(S, Hash, Key, Spot0)
    ->  true
    ;   (   domus_free_spot(Grid, R, Spot1,
                            [clutter_margin(CM), edge_margin(EM), prefer(Prefer)])
        ->  Spot0 = Spot1
        ;   Spot0 = none
        ),
        forall(stale_spot(S, Hash, Key, H1, K1),
               retractall(free_spot_memo(S, H1, K1, _))),
        assertz(free_spot_memo(S, Hash, Key, Spot0))
    ),
    Spot0 \== none,
    Spot = Spot0.

% A memo of S for another grid, or for the same object and margins from another position.
stale_spot(S, Hash, key(R, CM, EM, Prefer), H1, K1) :-
    free_spot_memo(S, H1, K1, _),
    (   H1 \== Hash
    ->  true
    ;   K1 = key(R1, CM1, EM1, P1),
        R1 == R, CM1 == CM, EM1 == EM, P1 \== Prefer
    ).

place_why(Object, S, point(X, Y, Z), Q, Score, Why) :-
    object_radius(Object, R),
    robot_prefer(Prefer),
    supporting_why(S, Q, SWhy),
    map_surface(S, _, Props),
    memberchk(occupancy(Grid), Props),
    q(Q, clutter_margin, CM),
    q(Q, edge_margin, EM),
    surface_free_spot(S, Grid, R, CM, EM, Prefer, spot(point(X, Y), CC, EC, Area, _)),
    place_score_(Props, X, Y, Z, Area, Prefer, Q, Flat, AreaTerm, Near, Dist, Score),
    object_footprint(Object, Shape),
    NeedC is R + CM,
    NeedE is R + EM,
    Why = [ rule(place_for/4),
            fact(object_footprint(Object, Shape)),
            derived(footprint_radius(R))
          | SWhy1 ],
    append(SWhy,
           [ measured(clutter_clearance(CC), at_least(NeedC)),
             measured(edge_clearance(EC), at_least(NeedE)),
             measured(free_area(Area)),
             measured(distance_to_robot(Dist)),
             derived(score(Score), from(flatness(Flat), free_area(AreaTerm), nearness(Near)))
           ], SWhy1).

% plane_z(+Props, +X, +Y, -Z): the height of the surface's plane at (X, Y).
plane_z(Props, X, Y, Z) :-
    memberchk(center(point(CX, CY, CZ)), Props),
    memberchk(normal(NX, NY, NZ), Props),
    Z is CZ - (NX*(X-CX) + NY*(Y-CY)) / NZ.

                 /*******************************
                 *        SITTING, LYING        *
                 *******************************/

%!  agent_posture(?Agent, ?Posture, -Requirements) is nondet.
%
%   What Agent needs to take Posture (`sitting`, `lying`): the surface
%   heights [m] and the least area [m^2], as heights(Min, Max) and
%   min_area(A).  Extensible (multifile, dynamic): a fact added is checked
%   when can_sit/3 or can_lie/3 uses it (Min =< Max finite numbers, A a
%   finite number >= 0).  Not exported, so that a program may have an
%   agent_posture/3 of its own: ask and add facts with the module, as
%   `domus_queries:agent_posture(A, P, R)` and
%   `assertz(domus_queries:agent_posture(child, sitting, [heights(0.2, 0.6), min_area(0.03)]))`.

:- multifile agent_posture/3.
:- dynamic agent_posture/3.

agent_posture(person, sitting, [heights(0.30, 0.80), min_area(0.04)]).
agent_posture(person, lying,   [heights(0.15, 0.90), min_area(0.80)]).
agent_posture(robot,  sitting, [heights(0.30, 0.60), min_area(0.10)]).

%!  can_sit(+Agent, -Furniture, -Point) is nondet.
%
%   Agent (`person`, `robot`, or one of agent_posture/3) can sit on
%   Furniture, a present map instance whose class affords `sitting` in the
%   ontology (through the role of its main part: chair seat, couch
%   cushion, bed mattress), with the main surface at a height and of an
%   area that suit Agent.  Point, on that surface, is its free cell
%   deepest inside the part seen (nearest the surface's centre among
%   equally deep ones): the centre of a surface's points can lie off it
%   (an L-shaped couch, a ring).  Without an occupancy grid, or without
%   a free cell, Point is the centre.  Nearest to the robot first.
%
%   @error instantiation_error if Agent is unbound; type_error(atom, Agent).
%   @error existence_error(agent_posture, Agent-Posture) when no
%   agent_posture/3 fact is about Agent.  An Agent with facts for other
%   postures only has no answer (can_lie(robot, F, P) fails).
%   @error domain_error(agent_posture, agent_posture(Agent, Posture, Req))
%   for a fact whose requirements are not [heights(Min, Max), min_area(A)]
%   as agent_posture/3 describes.

can_sit(Agent, Furniture, Point) :-
    posture_answers(Agent, sitting, Furniture, Point).

%!  can_lie(+Agent, -Furniture, -Point) is nondet.
%
%   Like can_sit/3 for the affordance `lying` (a bed's mattress).
%
%   @error as can_sit/3.

can_lie(Agent, Furniture, Point) :-
    posture_answers(Agent, lying, Furniture, Point).

posture_answers(Agent, Posture, Furniture, Point) :-
    posture_query(Posture, PI),
    in_context(PI, [], must_be(atom, Agent)),
    (   agent_posture(Agent, _, _)
    ->  true
    ;   findall(A, agent_posture(A, _, _), As0), sort(As0, As),
        atomic_list_concat(As, ', ', Known),
        format(string(Msg), "no agent_posture/3 fact is about agent ~q (known: ~w)", [Agent, Known]),
        throw(error(existence_error(agent_posture, Agent-Posture), context(PI, Msg)))
    ),
    forall(agent_posture(Agent, Posture, Req), check_posture(Agent, Posture, Req)),
    \+ \+ agent_posture(Agent, Posture, _),  % an agent without this posture (a robot lying): no answer
    % each piece once, whichever fact of the agent's (any one suffices) or ontology path fits
    findall(D-(F-P), ( map_instance(F, _, present),
                       once(posture_why(Agent, Posture, F, P, _)),
                       robot_distance(P, D) ), L0),
    keysort(L0, L),
    member(_-(Furniture-Point), L).

% check_posture(+Agent, +Posture, +Req): an agent_posture/3 fact (extensible) is sound.
check_posture(Agent, Posture, Req) :-
    (   is_list(Req),
        memberchk(heights(HMin, HMax), Req), posture_number(HMin), posture_number(HMax),
        HMin =< HMax,
        memberchk(min_area(AMin), Req), posture_number(AMin), AMin >= 0
    ->  true
    ;   posture_query(Posture, PI),
        throw(error(domain_error(agent_posture, agent_posture(Agent, Posture, Req)),
                    context(PI, "requirements are [heights(Min, Max), min_area(A)]: \c
                                 Min =< Max and A >= 0 finite numbers [m, m^2]")))
    ).

posture_number(X) :-
    number(X), X =:= X, abs(X) =< 1.0e6.

posture_query(sitting, can_sit/3).
posture_query(lying, can_lie/3).

posture_why(Agent, Posture, F, Center, Why) :-
    agent_posture(Agent, Posture, Req),
    memberchk(heights(HMin, HMax), Req),
    memberchk(min_area(AMin), Req),
    map_instance(F, Class, present),
    kb_class_affords(Class, Posture, Via),
    map_surface(F, F, Props),               % the main surface
    memberchk(height(H), Props),
    memberchk(area(A), Props),
    H >= HMin, H =< HMax,
    A >= AMin,
    posture_point(F, Props, Center, PointWhy),
    Why = [ rule(posture_answers/4),
            fact(agent_posture(Agent, Posture, Req)),
            fact(map_instance(F, Class, present)),
            ontology(affords(Class, Posture, Via)),
            measured(height(H), within(HMin, HMax)),
            measured(area(A), at_least(AMin)),
            PointWhy
          ].

% posture_point(+F, +Props, -Point, -Why): where on surface F to sit or lie: the free cell of
% its occupancy grid deepest inside the seen surface (nearest the centre among equally deep
% ones), on the surface's plane.  The centre of the seen points lies off the surface when the
% surface is not convex (an L-shaped couch, a box's rim); the centre itself when the surface
% has no grid (perceived without a cloud) or no free cell.
posture_point(F, Props, Point, Why) :-
    memberchk(center(C), Props),
    C = point(CX, CY, _),
    (   memberchk(occupancy(Grid), Props),
        surface_free_spot(F, Grid, 0.001, 0.0, 0.0, point(CX, CY),
                          spot(point(X, Y), CC, EC, _, _))
    ->  plane_z(Props, X, Y, Z),
        Point = point(X, Y, Z),
        Clearance is min(CC, EC),
        Why = measured(seen_surface_clearance(Clearance), deepest_free_cell)
    ;   Point = C,
        Why = derived(point(surface_centre))
    ).

robot_distance(point(X, Y, _), D) :-
    (   map_robot_position(point(RX, RY, _))
    ->  D is sqrt((X-RX)**2 + (Y-RY)**2)
    ;   D = 0.0
    ).

                 /*******************************
                 *      FREE AND CLUTTERED      *
                 *******************************/

%!  free_surface(?Surface, -FreeAreaM2) is nondet.
%
%   Surface is a supporting surface with nothing standing on it (no
%   clutter cell in its occupancy grid); FreeAreaM2 is the area of its
%   seen, free cells [m^2].

free_surface(S, Area) :-
    free_why(S, Area, _).

free_why(S, Area, Why) :-
    query_options([], Q),
    supporting_why(S, Q, SWhy),
    map_surface(S, _, Props),
    memberchk(occupancy(Grid), Props),
    domus_clutter_blobs(Grid, []),
    grid_count(Grid, 0'., Free),
    Grid = occupancy_grid(_, _, Cell, _, _, _, _),
    Area is Free * Cell * Cell,
    Why = [rule(free_surface/2), measured(clutter_cells(0)), measured(free_area(Area)) | SWhy].

grid_count(occupancy_grid(_, _, _, _, _, Rows, _), Code, N) :-
    foldl(count_code(Code), Rows, 0, N).

% A named helper, not a lambda: a compiled yall lambda would not see Code.
count_code(Code, Row, N0, N) :-
    string_codes(Row, Cs),
    include(==(Code), Cs, Ms),
    length(Ms, K),
    N is N0 + K.

%!  stands_on(?Surface, -Thing) is nondet.
%
%   Thing stands on Surface: `clutter(point(X,Y,Z), AreaM2)`, a connected
%   group of occupied cells of the surface's occupancy grid, Z the
%   surface's height there, AreaM2 its footprint [m^2].  Largest first.

stands_on(S, Thing) :-
    stands_why(S, Thing, _).

stands_why(S, clutter(point(X, Y, Z), Area), Why) :-
    map_surface(S, I, Props),
    map_instance(I, _, present),
    memberchk(occupancy(Grid), Props),
    domus_clutter_blobs(Grid, Blobs),
    member(blob(point(X, Y), Area, Cells, Box), Blobs),
    plane_z(Props, X, Y, Z),
    Grid = occupancy_grid(_, _, _, _, _, _, From),
    Why = [ rule(stands_on/2),
            fact(map_surface(S, I)),
            measured(occupied_cells(Cells), box(Box)),
            measured(clutter_heights(from(From)))
          ].

                 /*******************************
                 *            PLACES            *
                 *******************************/

%!  furniture_near(+Point, +RadiusM, -Instance, -DistanceM) is nondet.
%
%   Instance (present or missing) has its position within RadiusM of
%   Point (point(X,Y,Z) or X-Y, map frame; distance on the floor plane)
%   [m].  Nearest first.
%
%   @error instantiation_error if Point, a coordinate or RadiusM is
%   unbound.
%   @error type_error(point, Point) if Point is neither point(X,Y,Z) nor
%   X-Y; type_error(number, C) for a coordinate or RadiusM that is not a
%   number.
%   @error domain_error(point, Point) for a coordinate that is not finite
%   or lies beyond 1e6 m of the origin.
%   @error domain_error(radius, RadiusM) for a radius that is negative or
%   not finite.

furniture_near(Point, Radius, Instance, Dist) :-
    in_context(furniture_near/4, [],
               ( point_xy(Point, X, Y, furniture_near/4), check_radius(Radius, furniture_near/4) )),
    findall(D-I, ( map_pose(I, point(IX, IY, _), _),
                   D is sqrt((IX-X)**2 + (IY-Y)**2),
                   D =< Radius ), L0),
    keysort(L0, L),
    member(Dist-Instance, L).

% point_xy(+Point, -X, -Y, +PI): the floor coordinates of Point, checked.
point_xy(P, _, _, _) :-
    var(P), !,
    instantiation_error(P).
point_xy(point(X, Y, Z), X, Y, PI) :- !,
    check_coordinates(point(X, Y, Z), [X, Y, Z], point, PI).
point_xy(X-Y, X, Y, PI) :- !,
    check_coordinates(X-Y, [X, Y], point, PI).
point_xy(P, _, _, PI) :-
    throw(error(type_error(point, P), context(PI, "a point is point(X,Y,Z) or X-Y"))).

% check_coordinates(+Term, +Cs, +Domain, +PI): the coordinates Cs of Term are numbers (type
% errors), finite and within 1e6 m of the origin (domain_error(Domain, Term)): the queries'
% distances and crossings are then computed without overflow.
check_coordinates(Term, Cs, Domain, PI) :-
    maplist(must_be(number), Cs),
    (   maplist(map_coordinate, Cs)
    ->  true
    ;   format(string(Msg), "the coordinates of ~q must be finite numbers within 1e6 m of \c
                             the origin [m]", [Term]),
        throw(error(domain_error(Domain, Term), context(PI, Msg)))
    ).

map_coordinate(C) :-
    C =:= C,                    % not NaN
    abs(C) =< 1.0e6.

check_radius(R, PI) :-
    must_be(number, R),
    (   R =:= R, R >= 0, R =\= inf
    ->  true
    ;   throw(error(domain_error(radius, R),
                    context(PI, "RadiusM is a finite number >= 0 [m]")))
    ).

%!  furniture_in_region(+Region, -Instance) is nondet.
%
%   Instance (present or missing, as for furniture_near/4) has its position
%   in Region, `box(X0, Y0, X1, Y1)` (two opposite corners, in either
%   order) or `polygon([X-Y, ...])` (at least three vertices) on the floor
%   plane of the map frame [m].
%
%   @error instantiation_error if Region, a vertex or a coordinate is
%   unbound.
%   @error type_error(number, C) for a coordinate that is not a number;
%   type_error(pair, V) for a polygon vertex that is not X-Y;
%   type_error(list, L) for polygon(L) with L not a list.
%   @error domain_error(region, Region) for another term, a polygon of
%   fewer than three vertices, or a coordinate that is not finite or lies
%   beyond 1e6 m of the origin.

furniture_in_region(Region, Instance) :-
    in_context(furniture_in_region/2, [], region_check(Region)),
    map_pose(Instance, point(X, Y, _), _),
    in_region(Region, X, Y).

region_check(R) :-
    var(R), !,
    instantiation_error(R).
region_check(box(A, B, C, D)) :- !,
    check_coordinates(box(A, B, C, D), [A, B, C, D], region, furniture_in_region/2).
region_check(polygon(L)) :- !,
    must_be(list, L),
    maplist(polygon_vertex, L, Cs0),
    append(Cs0, Cs),
    check_coordinates(polygon(L), Cs, region, furniture_in_region/2),
    length(L, N),
    (   N >= 3
    ->  true
    ;   throw(error(domain_error(region, polygon(L)),
                    context(furniture_in_region/2, "a polygon has at least three vertices")))
    ).
region_check(R) :-
    throw(error(domain_error(region, R),
                context(furniture_in_region/2, "a region is box(X0,Y0,X1,Y1) or polygon([X-Y,...])"))).

polygon_vertex(V, [X, Y]) :-
    must_be(pair, V),
    V = X-Y.

in_region(box(X0, Y0, X1, Y1), X, Y) :-
    X >= min(X0, X1), X =< max(X0, X1), Y >= min(Y0, Y1), Y =< max(Y0, Y1).
in_region(polygon(Vs), X, Y) :-
    last(Vs, Last),
    crossings([Last|Vs], X, Y, 0, C),
    C mod 2 =:= 1.

crossings([_], _, _, C, C) :- !.
crossings([AX-AY, BX-BY|Vs], X, Y, C0, C) :-
    (   above(AY, Y, TA), above(BY, Y, TB), TA =\= TB,
        X < AX + (Y - AY) * (BX - AX) / (BY - AY)
    ->  C1 is C0 + 1
    ;   C1 = C0
    ),
    crossings([BX-BY|Vs], X, Y, C1, C).

above(A, B, T) :- ( A > B -> T = 1 ; T = 0 ).

                 /*******************************
                 *           EXPLAIN            *
                 *******************************/

%!  explain(:Goal) is nondet.
%
%   Runs Goal (one of the queries of this module) and prints, for each
%   answer, what it rests on (see explain/2).
%
%   @error as explain/2.

:- meta_predicate explain(0).

explain(_:Goal) :-
    explain(Goal, Why),
    explanation_lines(Why, Lines),
    format("~W~n  because:~n", [Goal, [quoted(true), spacing(next_argument)]]),
    forall(member(L, Lines), format("    - ~s~n", [L])).

%!  explainable_goal(+Goal) is semidet.
%
%   True when explain/2 knows Goal (possibly Module:Goal): one of the
%   queries place_for/3,4, supporting_surface/1,2, can_sit/3, can_lie/3,
%   free_surface/2, stands_on/2, furniture_near/4.  `domus ask` explains
%   the solutions of such goals.

explainable_goal(Goal) :-
    strip_module(Goal, _, G),
    callable(G),
    \+ \+ explainable(G, _, _).

%!  explanation_lines(+Explanation, -Lines) is det.
%
%   Lines (strings) are the items of Explanation (explain/2) written for a
%   person: the kind, then the statement, floats to 4 decimals, e.g.
%   "measured: tilt_deg(2.7924), at_most(10.0)",
%   "ontology: affords(dining_table, supporting, role(top))".

explanation_lines(Why, Lines) :-
    must_be(list, Why),
    maplist(explanation_line, Why, Lines).

explanation_line(Item, Line) :-
    rounded(Item, R),
    (   compound(R), compound_name_arguments(R, Kind, Args), Args \== []
    ->  maplist(term_text, Args, Texts),
        atomic_list_concat(Texts, ', ', Body),
        format(string(Line), "~w: ~w", [Kind, Body])
    ;   term_text(R, Line)
    ).

term_text(T, Text) :-
    format(string(Text), "~W", [T, [quoted(true), spacing(next_argument)]]).

% rounded(+Term, -Rounded): floats to 4 decimals (measurements in metres: 0.1 mm).
rounded(F, R) :-
    float(F), !,
    (   F =:= F, abs(F) < 1.0e15 -> R is round(F * 10000) / 10000.0 ; R = F ).
rounded(T, T) :- \+ compound(T), !.
rounded(T, R) :-
    compound_name_arguments(T, N, As),
    maplist(rounded, As, Rs),
    compound_name_arguments(R, N, Rs).

%!  explain(+Goal, -Explanation) is nondet.
%
%   Goal is an answer of one of the queries place_for/3,4,
%   supporting_surface/1,2, can_sit/3, can_lie/3, free_surface/2,
%   stands_on/2, furniture_near/4 (its variables are bound as by the
%   query, in the same order), and Explanation lists what it rests on:
%
%     - rule(Name/Arity): the rule that gave the answer;
%     - fact(F): facts of the map and the knowledge base
%       (map_instance/3, observation(N), object_footprint/2, ...);
%     - ontology(S): statements of the ontology used (affords(Class,
%       Affordance, Via), not_soft(Role), ...);
%     - measured(M, Test): a measurement and the threshold it passed;
%     - derived(D): values computed from them (score, radius).
%
%   @error instantiation_error if Goal is unbound.
%   @error domain_error(explainable_goal, Goal) for another goal.

explain(Goal0, Why) :-
    strip_module(Goal0, _, Goal),
    (   var(Goal)                   % explainable/3 would bind it to the first query
    ->  throw(error(instantiation_error, context(explain/2, "the goal to explain is unbound")))
    ;   explainable(Goal, Run, Why)
    ->  call(Run)
    ;   throw(error(domain_error(explainable_goal, Goal),
                    context(explain/2, "explain/2 knows the goals of domus_queries")))
    ).

explainable(place_for(O, S, P), ( place_for(O, S, P), query_options([], Q),
                                  once(place_why(O, S, P, Q, _, Why)) ), Why).
explainable(place_for(O, S, P, Opts), ( place_for(O, S, P, Opts), query_options(Opts, Q),
                                        once(place_why(O, S, P, Q, _, Why)) ), Why).
explainable(supporting_surface(S), ( supporting_surface(S), query_options([], Q),
                                     once(supporting_why(S, Q, Why)) ), Why).
explainable(supporting_surface(S, Opts), ( supporting_surface(S, Opts), query_options(Opts, Q),
                                           once(supporting_why(S, Q, Why)) ), Why).
explainable(can_sit(A, F, P), ( can_sit(A, F, P), once(posture_why(A, sitting, F, P, Why)) ), Why).
explainable(can_lie(A, F, P), ( can_lie(A, F, P), once(posture_why(A, lying, F, P, Why)) ), Why).
explainable(free_surface(S, A), ( free_surface(S, A), once(free_why(S, A, Why)) ), Why).
explainable(stands_on(S, T), ( stands_on(S, T), once(stands_why(S, T, Why)) ), Why).
explainable(furniture_near(P, R, I, D),
            ( furniture_near(P, R, I, D), map_pose(I, IP, _), map_instance(I, C, St) ),
            [ rule(furniture_near/4), fact(map_instance(I, C, St)), fact(map_pose(I, IP)),
              measured(distance(D), at_most(R)) ]).

                 /*******************************
                 *           OPTIONS            *
                 *******************************/

% query_option(?PI, ?Option): Option is one of the predicate's.  The free-spot margins are
% place_for/4's only: supporting_surface/2 would take and ignore them.
query_option(_, max_tilt_deg(_)).
query_option(_, max_flat_dev(_)).
query_option(_, reach(_, _)).
query_option(place_for/4, clutter_margin(_)).
query_option(place_for/4, edge_margin(_)).
query_option(_, unrecognised(_)).

% query_options(+Options, -Q): the defaults (the settings).
query_options(Options, Q) :-
    query_options(Options, place_for/4, Q).

% in_context(+PI, +Inner, :Goal): Goal (a check of the caller's arguments), its errors given PI,
% the predicate the user called, as their context when they have none (must_be/2's) or name
% one of the helpers Inner (object_radius/2 for place_for/4): messages then name PI.
in_context(PI, Inner, Goal) :-
    catch(Goal, error(E, C), relabel_error(PI, Inner, E, C)).

relabel_error(PI, Inner, E, C) :-
    (   var(C)
    ->  throw(error(E, context(PI, _)))
    ;   C = context(P, Msg), ( var(P) ; memberchk(P, Inner) )
    ->  throw(error(E, context(PI, Msg)))
    ;   throw(error(E, C))
    ).

% query_options(+Options, +PI, -Q): Q a list Name-Value with every query parameter; errors
% name PI, the predicate asked.
query_options(Options, PI, Q) :-
    must_be(list, Options),
    forall(member(O, Options),
           (   var(O) -> instantiation_error(O)
           ;   \+ \+ query_option(PI, O) -> true
           ;   findall(T, ( query_option(PI, K), option_text(K, T) ), Ts),
               atomic_list_concat(Ts, ', ', Known),
               format(string(Msg), "known: ~w", [Known]),
               throw(error(domain_error(query_option, O), context(PI, Msg)))
           )),
    (   memberchk(unrecognised(U0), Options)
    ->  must_be(boolean, U0), U = U0
    ;   kb_setting(unrecognised, U)
    ),
    (   memberchk(reach(RMin, RMax), Options)
    ->  kb_check_setting(reach_min, RMin, PI), kb_check_setting(reach_max, RMax, PI),
        (   RMin < RMax                 % as the settings reach_min < reach_max
        ->  true
        ;   throw(error(domain_error(reach, reach(RMin, RMax)),
                        context(PI, "reach(Min, Max) needs Min < Max")))
        )
    ;   kb_setting(reach_min, RMin), kb_setting(reach_max, RMax)
    ),
    findall(N-V, ( member(N, [max_tilt_deg, max_flat_dev, clutter_margin, edge_margin]),
                   O =.. [N, V0],
                   (   memberchk(O, Options) -> kb_check_setting(N, V0, PI), V = V0
                   ;   kb_setting(N, V)
                   ) ), Q0),
    Q = [reach-reach(RMin, RMax), unrecognised-U|Q0].

option_text(max_tilt_deg(_), "max_tilt_deg(D)").
option_text(max_flat_dev(_), "max_flat_dev(M)").
option_text(reach(_, _), "reach(Min, Max)").
option_text(clutter_margin(_), "clutter_margin(M)").
option_text(edge_margin(_), "edge_margin(M)").
option_text(unrecognised(_), "unrecognised(Bool)").

q(Q, Name, Value) :-
    memberchk(Name-Value, Q).
