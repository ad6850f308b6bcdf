:- module(domus_views,
          [ domus_model_views/2,        % ?Name, -Views
            domus_model_view/4,         % ?Name, ?View, -Vertices, -Weights
            domus_view_names/1          % -Names
          ]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).

/** <module> Partial views of furniture models

A partial view (core paper §3.3, §4.3) is the sub-graph of a model that the
robot sees from one of four quadrants around the piece: front_left,
front_right, back_left, back_right (Fig. 11).  It is derived from what each
vertex faces (the `faces(Side)` placement of its model file): from quadrant
(F, S), F in {front, back} and S in {left, right}, a vertex is visible when it
faces F, S, `up` (horizontal planes) or `any` (legs, thin boards seen from
everywhere).  Vertices listed as opposite (`opposites(List)`) face opposite
sides, so no view holds both (checked by library(domus_models)).

The views of a model are `full` (the whole graph, always first) and then the
quadrant views that differ from it and from each other, in the order
front_left, front_right, back_left, back_right: a quadrant view equal to the
full graph or to an earlier view is a duplicate and dropped, so a dining
table, all of whose vertices are visible from everywhere, has only `full`
(Table 3).

The weight of a vertex in a view (§5.3) is its share of the view's total
area (the `area` feature values of the model), unless the model file gives
the view's weights explicitly (weights/3).
*/

%!  domus_view_names(-Names) is det.
%
%   The view names, in order: [full, front_left, front_right, back_left,
%   back_right].

domus_view_names([full, front_left, front_right, back_left, back_right]).

%!  domus_model_views(?Name, -Views) is nondet.
%
%   Views of loaded model Name: a list view(View, Vertices, Weights),
%   Vertices the vertex names in the order of the model file, Weights the
%   matching list of weights (floats summing to 1).

domus_model_views(Name, Views) :-
    domus_models:domus_model(Name),
    domus_models:domus_model_term(Name, T),
    model_term_views(T, Views).

%!  domus_model_view(?Name, ?View, -Vertices, -Weights) is nondet.
%
%   One view of loaded model Name, as in domus_model_views/2.

domus_model_view(Name, View, Vertices, Weights) :-
    domus_model_views(Name, Views),
    member(view(View, Vertices, Weights), Views).

quadrant(front_left,  front, left).
quadrant(front_right, front, right).
quadrant(back_left,   back,  left).
quadrant(back_right,  back,  right).

% model_term_views(+ModelTerm, -Views): ModelTerm as domus_models:domus_model_term/2.
model_term_views(model(_, _, _, Vertices, _, Explicit), Views) :-
    findall(V, member(vertex(V, _, _, _, _), Vertices), All),
    findall(Q-Vs,
            ( quadrant(Q, F, S),
              findall(V, ( member(vertex(V, _, _, _, P), Vertices),
                           faces(P, Fa),
                           visible(Fa, F, S) ),
                      Vs) ),
            Quads),
    distinct_views(Quads, [All], Partial),
    maplist(weighted(Vertices, Explicit), [full-All|Partial], Views).

faces(P, Fa) :-
    (   memberchk(faces(Fa0), P) -> Fa = Fa0 ; Fa = any ).

visible(any, _, _).
visible(up, _, _).
visible(F, F, _).
visible(S, _, S).

distinct_views([], _, []).
distinct_views([Q-Vs|Qs], Seen, Views) :-
    (   ( Vs == [] ; memberchk(Vs, Seen) )
    ->  Views = Views1
    ;   Views = [Q-Vs|Views1]
    ),
    distinct_views(Qs, [Vs|Seen], Views1).

weighted(Vertices, Explicit, View-Vs, view(View, Vs, Ws)) :-
    (   memberchk(View-EW, Explicit)
    ->  maplist(explicit_weight(EW), Vs, Ws)
    ;   maplist(vertex_area(Vertices), Vs, As),
        sum_list(As, Total),
        (   Total > 0
        ->  maplist(area_share(Total), As, Ws)
        ;   length(Vs, N),                       % all areas 0: equal shares
            length(Ws, N),
            W is 1.0 / N,
            maplist(=(W), Ws)
        )
    ).

% Named helpers rather than lambdas: a yall lambda compiled by goal expansion does not see
% the clause's variables unless they are declared, and whether it is compiled depends on
% whether library(yall) happened to be loaded first.
explicit_weight(EW, V, W) :- memberchk(V-W0, EW), W is float(W0).   % 1 or 1r2 as written: a float

vertex_area(Vertices, V, A) :-
    memberchk(vertex(V, _, _, F, _), Vertices),
    memberchk(area(A, _), F).

area_share(Total, A, W) :- W is float(A / Total).   % integer areas 1 / 1 gave the integer 1
