% Centre (coffee) table: a low rigid top on four legs (core paper §5: "center table").
%
% Category model (values = middle of the ordinary range, epsilon = half of it; metres, m2;
% see dining_table.pl for what the features measure and docs/models.md for the sources).
%
%   top: 0.36-0.48 m high; 0.45x0.8 m (0.36 m2, a small coffee table) to 0.7x1.3 m
%        (0.9 m2): the whole top, 0.36-0.9 m2. Occlusion is left to the recognition's
%        max_occlusion (a candidate shows at least half of 0.36 m2); the earlier range,
%        0.2-0.9 m2 "partly occluded", counted occlusion twice and let a candidate show
%        0.1 m2, half a chair's seat. Rigid: deviation 0-0.02 m.
%   legs: 0.10 m (floor cut) to ~0.38 m: mean z 0.20-0.30 m, deviation 0.05-0.11 m,
%        own-plane area 0.005-0.045 m2.

model(centre_table, [kind(category),
                     description("centre (coffee) table: a rigid top 0.36-0.48 m high on four legs")]).
main(centre_table, top).

%      model         vertex  type        role  features                                                          placement
vertex(centre_table, top,    horizontal, top,  [height(0.42, 0.06), height_dev(0.010, 0.010), area(0.63, 0.27)],  [faces(up)]).
vertex(centre_table, leg1,   leg,        leg,  [height(0.25, 0.05), height_dev(0.08, 0.03), area(0.025, 0.02)],   [relation(under)]).
vertex(centre_table, leg2,   leg,        leg,  [height(0.25, 0.05), height_dev(0.08, 0.03), area(0.025, 0.02)],   [relation(under)]).
vertex(centre_table, leg3,   leg,        leg,  [height(0.25, 0.05), height_dev(0.08, 0.03), area(0.025, 0.02)],   [relation(under)]).
vertex(centre_table, leg4,   leg,        leg,  [height(0.25, 0.05), height_dev(0.08, 0.03), area(0.025, 0.02)],   [relation(under)]).

edge(centre_table, top, leg1).
edge(centre_table, top, leg2).
edge(centre_table, top, leg3).
edge(centre_table, top, leg4).
