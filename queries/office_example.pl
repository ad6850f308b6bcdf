/*  The map the query examples ask: the real office frame data/pcl/office1.pcd, perceived.

    The frame is levelled and extracted (domus_scene/3) and its furniture recognised by
    library(domus_recognise) (scene_recognition/3): the desk top (h0, 0.81 m) as a
    dining_table, two planes (h3 at 0.34 m, h4 at 0.50 m, the office chair's seat) as
    chairs, and a plane at 0.55 m (h2) that no model matches well enough as `unknown` (the
    only vertical plane rising above it reaches 1.55 m: no chair's backrest).  Everything - the classes,
    the measurements, the occupancy above the desk - comes from the frame.

    office_map/0 clears the map and perceives the frame; office_move_chair(+DX, +DY)
    perceives it again with the best-scoring chair's detection (the office chair, chair_2 in
    the map; chair_1 is a low plane also taken for a chair) moved by (DX, DY) [m]: a stand-in
    for a second frame after someone moved that chair (the shipped data has one frame).
*/
:- module(office_example, [office_map/0, office_move_chair/2, office_cloud/1]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(aggregate)).
:- use_module(library(domus)).
:- use_module(library(domus_map)).

:- dynamic cached_cloud/1.
:- prolog_load_context(directory, Dir),
   file_directory_name(Dir, Root),
   atomic_list_concat([Root, 'data/pcl/office1.pcd'], /, P),
   retractall(cached_cloud(_)),
   assertz(cached_cloud(path(P))).

office_cloud(C) :-
    cached_cloud(path(P)),
    domus_load_cloud(P, C).

office_recognition(C, Recognition) :-
    office_cloud(C),
    domus_scene(C, Scene, []),
    scene_recognition(Scene, Recognition, []).

office_map :-
    map_clear,
    office_recognition(C, Rec),
    perceive(Rec, identity, [cloud(C)]).

office_move_chair(DX, DY) :-
    office_recognition(C, recognition(Scene, Fs0)),
    (   aggregate_all(max(S, F), (member(F, Fs0), F = furniture(_, chair, S, _)), max(_, Best)),
        append(Before, [Best|After], Fs0)
    ->  move_furniture(DX, DY, Best, Moved),
        append(Before, [Moved|After], Fs)
    ;   Fs = Fs0                                    % no chair recognised: nothing to move
    ),
    perceive(recognition(Scene, Fs), identity, [cloud(C)]).

move_furniture(DX, DY, furniture(Id, Class, S, Props0), furniture(Id, Class, S, Props)) :-
    maplist(move_prop(DX, DY), Props0, Props).

move_prop(DX, DY, position(P0), position(P)) :- !, move_point(DX, DY, P0, P).
move_prop(DX, DY, components(Cs0), components(Cs)) :- !,
    maplist(move_component(DX, DY), Cs0, Cs).
move_prop(_, _, P, P).

move_component(DX, DY, component(Id, T, P0), component(Id, T, P)) :-
    maplist(move_cprop(DX, DY), P0, P).

move_cprop(DX, DY, center(C0), center(C)) :- !, move_point(DX, DY, C0, C).
move_cprop(DX, DY, footprint(F0), footprint(F)) :- !,
    maplist(move_xy(DX, DY), F0, F).
move_cprop(_, _, P, P).

move_xy(DX, DY, X0-Y0, X-Y) :-
    X is X0 + DX, Y is Y0 + DY.

move_point(DX, DY, point(X0, Y0, Z), point(X, Y, Z)) :-
    X is X0 + DX, Y is Y0 + DY.
