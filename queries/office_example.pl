/*  The map the query examples ask: the real office frame data/pcl/office1.pcd, perceived.

    Recognition (the furniture classes) is another part of Domus; here the two pieces of
    furniture of the frame are named by hand from the extracted components: the horizontal
    plane at 0.81 m (the desk top, h0) is a dining_table, the one at 0.50 m (the office
    chair's seat, h4) is a chair. Everything else - the components, their measurements, the
    occupancy above the desk - comes from the frame.

    office_map/0 clears the map and perceives the frame; office_move_chair(+DX, +DY) perceives
    it again with the chair's detection moved by (DX, DY) [m]: a stand-in for a second frame
    after someone moved the chair.
*/
:- module(office_example, [office_map/0, office_move_chair/2, office_cloud/1]).
:- use_module(library(lists)).
:- use_module(library(apply)).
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

office_recognition(C, recognition(Scene, [Desk, Chair])) :-
    office_cloud(C),
    domus_scene(C, Scene, []),
    furniture_at(Scene, f0, dining_table, 0.81, Desk),
    furniture_at(Scene, f1, chair, 0.50, Chair).

% The largest horizontal component within 5 cm of height H, as a furniture/4 term.
furniture_at(scene(_, _, Cs, _), Id, Class, H, furniture(Id, Class, 1.0, Props)) :-
    findall(A-C, ( member(C, Cs), C = component(_, horizontal, P),
                   memberchk(height(H0), P), abs(H0 - H) < 0.05,
                   memberchk(area(A), P) ), L),
    max_member(_-component(CId, horizontal, CP), L),
    memberchk(center(Center), CP),
    Props = [ view(full), main(CId), matches([]), position(Center), yaw(0.0),
              candidates([candidate(Class, 1.0)]),
              components([component(CId, horizontal, CP)]) ].

office_map :-
    map_clear,
    office_recognition(C, Rec),
    perceive(Rec, identity, [cloud(C)]).

office_move_chair(DX, DY) :-
    office_recognition(C, recognition(Scene, [Desk, Chair0])),
    move_furniture(DX, DY, Chair0, Chair),
    perceive(recognition(Scene, [Desk, Chair]), identity, [cloud(C)]).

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
