% Dining table: a rigid top on four legs (core paper Fig. 10a, Table 3).
%
% Category model: values are the middle of the range of ordinary dining tables, epsilon
% (the second number of each feature) half of that range, so that Eq. 8 gives d = 0 for any
% ordinary piece. Units: metres, square metres. Heights are the mean z of the points the
% extraction keeps (above the 0.10 m floor cut), areas the occupied area on the component's
% own plane (docs/extraction.md §4). Sources: see docs/models.md, "Where the values come from".
%
%   top: 0.72-0.78 m high (ordinary dining height), 0.8x0.8 m (4 seats, 0.64 m2) to
%        1.0x2.0 m (8 seats); seen partly occluded (up to 50 %, the core paper's stated
%        limit): 0.4-1.6 m2 covers most views. Rigid: height deviation = sensor noise,
%        0-0.024 m (Kinect at 1-4 m; office1's desk measures 0.015 m).
%   legs: 0.72 m tall, seen from the 0.10 m floor cut to under the apron (~0.65 m):
%        mean z 0.35-0.47 m, deviation ~ length/sqrt(12) = 0.13-0.23 m, area on the own
%        plane 0.04-0.08 m wide x 0.55 m plus the occupancy closing: 0.01-0.09 m2.

model(dining_table, [kind(category),
                     description("dining table: a rigid top 0.72-0.78 m high on four legs")]).
main(dining_table, top).

%      model         vertex  type        role  features: name(Value, Epsilon)                                   placement
vertex(dining_table, top,    horizontal, top,  [height(0.75, 0.04), height_dev(0.012, 0.012), area(1.0, 0.6)],   [faces(up)]).
vertex(dining_table, leg1,   leg,        leg,  [height(0.41, 0.07), height_dev(0.18, 0.06), area(0.05, 0.04),
                                                center(0.0, 0.0, -0.34, 1.2)],                                     [relation(under)]).
vertex(dining_table, leg2,   leg,        leg,  [height(0.41, 0.07), height_dev(0.18, 0.06), area(0.05, 0.04),
                                                center(0.0, 0.0, -0.34, 1.2)],                                     [relation(under)]).
vertex(dining_table, leg3,   leg,        leg,  [height(0.41, 0.07), height_dev(0.18, 0.06), area(0.05, 0.04),
                                                center(0.0, 0.0, -0.34, 1.2)],                                     [relation(under)]).
vertex(dining_table, leg4,   leg,        leg,  [height(0.41, 0.07), height_dev(0.18, 0.06), area(0.05, 0.04),
                                                center(0.0, 0.0, -0.34, 1.2)],                                     [relation(under)]).

edge(dining_table, top, leg1).
edge(dining_table, top, leg2).
edge(dining_table, top, leg3).
edge(dining_table, top, leg4).
