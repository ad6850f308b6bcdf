:- module(domus_kb_serve,
          [ kb_map_json/1               % -JSON
          ]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(domus_kb)).
:- use_module(library(domus_map)).
:- use_module(library(domus_queries)).

/** <module> The knowledge base behind the Domus service

Fills the hooks of the service (`domus serve`, module domus_serve): which goals
are questions a client may ask (question/1), the world map as JSON
(map_json/1); the hook perceive/2 is defined by domus_map.  The service calls
questions in its own module, which sees module `user`; this file therefore
imports the query modules into `user`.

Load it into the service process (e.g. `domus serve --load prolog/domus_kb_serve.pl`
or Options::files of the embedding).
*/

:- user:use_module(library(domus_kb)).
:- user:use_module(library(domus_map)).
:- user:use_module(library(domus_queries)).

:- multifile domus_serve:question/1, domus_serve:map_json/1.

% Read-only questions: the queries, the map and the ontology. perceive/3, map_clear/0 and
% the other updates are not questions (POST /perceive goes through the hook perceive/2).
domus_serve:question(place_for(_, _, _)).
domus_serve:question(place_for(_, _, _, _)).
domus_serve:question(supporting_surface(_)).
domus_serve:question(free_surface(_, _)).
domus_serve:question(stands_on(_, _)).
domus_serve:question(can_sit(_, _, _)).
domus_serve:question(can_lie(_, _, _)).
domus_serve:question(furniture_near(_, _, _, _)).
domus_serve:question(furniture_in_region(_, _)).
domus_serve:question(explain(_, _)).
domus_serve:question(surface_flatness(_, _)).
domus_serve:question(map_instance(_, _, _)).
domus_serve:question(map_pose(_, _, _)).
domus_serve:question(map_pose_history(_, _)).
domus_serve:question(map_updates(_, _)).
domus_serve:question(map_last_observation(_)).
domus_serve:question(map_robot_position(_)).
domus_serve:question(kb_is_a(_, _)).
domus_serve:question(kb_class_affords(_, _)).
domus_serve:question(kb_furniture_class(_)).
domus_serve:question(object_footprint(_, _)).

domus_serve:map_json(JSON) :-
    kb_map_json(JSON).

%!  kb_map_json(-JSON) is det.
%
%   The world map as a JSON term (library(http/json) classic form):
%
%   ```
%   {"observations": N, "robot": [x, y, z] | null, "robot_yaw": rad | null,
%    "instances": [{"id", "class", "status", "position": [x, y, z], "yaw",
%                   "observations", "surfaces": [{"id", "role", "height", "area",
%                                                 "flat_dev", "supporting", "free_area"}]}]}
%   ```
%
%   Positions in the map frame [m], yaw [rad] (robot_yaw: of its base's x
%   axis, at the latest observation), areas [m^2]; free_area is
%   null for a surface perceived without its cloud.

kb_map_json(json([observations=N, robot=Robot, robot_yaw=RobotYaw, instances=Is])) :-
    (   map_last_observation(N0) -> N = N0 ; N = 0 ),
    (   map_robot_position(point(X, Y, Z)) -> Robot = [X, Y, Z] ; Robot = @(null) ),
    (   map_observation(N, Props),
        memberchk(map_from_base([R11, _, _, _, R21|_]), Props)
    ->  RobotYaw is atan2(R21, R11)          % base x in the map frame
    ;   RobotYaw = @(null)
    ),
    findall(I, map_instance(I, _, _), Ids0),
    sort(Ids0, Ids),
    maplist(instance_json, Ids, Is).

instance_json(Id, json([id=Id, class=Class, status=Status, position=[X, Y, Z], yaw=Yaw,
                        observations=K, surfaces=Ss])) :-
    map_instance(Id, Class, Status),
    map_pose(Id, point(X, Y, Z), Yaw),
    once(map_instance_property(Id, observations(K))),
    findall(S, map_surface(S, Id, _), SIds),
    maplist(surface_json, SIds, Ss).

surface_json(S, json([id=S, role=Role, height=H, area=A, flat_dev=FD,
                      supporting=Sup, free_area=Free])) :-
    map_surface(S, _, Props),
    memberchk(role(Role), Props),
    memberchk(height(H), Props),
    memberchk(area(A), Props),
    surface_flatness(S, FD),
    (   supporting_surface(S) -> Sup = @(true) ; Sup = @(false) ),
    (   memberchk(occupancy(occupancy_grid(_, _, Cell, _, _, Rows, _)), Props)
    ->  foldl([R, N0, N1]>>( string_codes(R, Cs), include(==(0'.), Cs, F),
                             length(F, L), N1 is N0 + L ), Rows, 0, NF),
        Free is NF * Cell * Cell
    ;   Free = @(null)
    ).
