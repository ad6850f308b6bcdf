% Chest of drawers: a rigid top on a box: front (the drawers), back and two sides, all
% below the top (core paper Fig. 13 and Table 2: partial front views left and right; the
% front and the back are never seen together, nor the two sides).
%
% Category model (values = middle of the ordinary range, epsilon = half of it; metres, m2;
% see dining_table.pl for what the features measure and docs/models.md for the sources).
%
%   top: 0.70-1.00 m high; 0.6x0.4 m (0.24 m2) to 1.2x0.5 m (0.6 m2): 0.15-0.6 m2 with
%        occlusion and objects on it. Rigid: deviation 0-0.02 m.
%   front, back: 0.10 m (floor cut) to the top: mean z 0.38-0.56 m, deviation
%        0.17-0.27 m, 0.6-1.2 m wide: 0.3-1.1 m2.
%   sides: same heights, 0.4-0.5 m deep: 0.15-0.45 m2.

model(chest_of_drawers, [kind(category),
                         description("chest of drawers: a rigid top 0.70-1.00 m high on a box")]).
main(chest_of_drawers, top).

%      model             vertex      type        role   features                                                        placement
vertex(chest_of_drawers, top,        horizontal, top,   [height(0.85, 0.15), height_dev(0.010, 0.010), area(0.38, 0.23)], [faces(up), front(long_side)]).
vertex(chest_of_drawers, front,      vertical,   front, [height(0.47, 0.10), height_dev(0.22, 0.05), area(0.7, 0.4)],     [at(front), faces(front), relation(below), opposites([back])]).
vertex(chest_of_drawers, back,       vertical,   back,  [height(0.47, 0.10), height_dev(0.22, 0.05), area(0.7, 0.4)],     [at(back), faces(back), relation(below), opposites([front])]).
vertex(chest_of_drawers, left_side,  vertical,   side,  [height(0.47, 0.10), height_dev(0.22, 0.05), area(0.3, 0.15)],    [at(left), faces(left), relation(below), opposites([right_side])]).
vertex(chest_of_drawers, right_side, vertical,   side,  [height(0.47, 0.10), height_dev(0.22, 0.05), area(0.3, 0.15)],    [at(right), faces(right), relation(below), opposites([left_side])]).

edge(chest_of_drawers, top, front).
edge(chest_of_drawers, top, back).
edge(chest_of_drawers, top, left_side).
edge(chest_of_drawers, top, right_side).
edge(chest_of_drawers, front, left_side).
edge(chest_of_drawers, front, right_side).
edge(chest_of_drawers, back, left_side).
edge(chest_of_drawers, back, right_side).
