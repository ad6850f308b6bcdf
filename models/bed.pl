% Bed: a soft mattress top, a headboard at its head, two sides and a foot end below the
% mattress (core paper §5 and Fig. 9: the bed's main plane is the least planar one).
%
% Category model (values = middle of the ordinary range, epsilon = half of it; metres, m2;
% see dining_table.pl for what the features measure and docs/models.md for the sources).
%
%   mattress: top 0.45-0.65 m (frame + mattress); single 0.9x2.0 m (1.8 m2) to king
%        1.8x2.0 m (3.6 m2), with pillows, duvet and occlusion: 1.0-3.8 m2; soft and
%        uneven: deviation 0.010-0.050 m (SUN RGB-D 000001/000002 measure 0.02-0.04 m).
%   headboard: from the floor cut to 0.9-1.2 m: mean z 0.45-0.65 m, deviation
%        0.20-0.32 m, 0.9-1.8 m wide: 0.6-1.8 m2; stands at the back. A board: from the
%        front its face shows above the mattress, from behind its back hides the mattress's
%        head end, so it is seen from every side: faces(any) (docs/models.md §3).
%        Its visible part may start at the mattress (above) or at the floor (across), and
%        its top is above the mattress either way: relation(rising).
%   sides and foot: the frame under the mattress, 0.10 m to 0.45-0.60 m: mean z
%        0.24-0.36 m, deviation 0.08-0.16 m; sides 2.0 m long (0.5-1.1 m2), the foot
%        0.9-1.8 m wide (0.3-0.9 m2). The two sides are opposite. The foot end may be a
%        footboard rising a little above the mattress: relation(touching), below or not.
%   legs / posts: many beds stand on legs or corner posts that show under or beside the
%        frame: from the floor cut up to 0.25-0.70 m: mean z 0.15-0.45 m, deviation
%        0.02-0.18 m, own-plane area 0.005-0.065 m2. Seen from everywhere.

model(bed, [kind(category),
            description("bed: a soft mattress 0.45-0.65 m high, headboard, sides, foot end, legs or posts")]).
main(bed, mattress).

%      model vertex      type        role      features                                                        placement
vertex(bed,  mattress,   horizontal, mattress, [height(0.55, 0.10), height_dev(0.030, 0.020), area(2.4, 1.4)],  [faces(up), front(short_side)]).
vertex(bed,  headboard,  vertical,   headboard,[height(0.55, 0.10), height_dev(0.26, 0.06), area(1.2, 0.6)],    [at(back), faces(any), relation(rising)]).
vertex(bed,  foot,       vertical,   front,    [height(0.30, 0.06), height_dev(0.12, 0.04), area(0.6, 0.3)],    [at(front), faces(front), relation(touching)]).
vertex(bed,  left_side,  vertical,   side,     [height(0.30, 0.06), height_dev(0.12, 0.04), area(0.8, 0.3)],    [at(left), faces(left), relation(below), opposites([right_side])]).
vertex(bed,  right_side, vertical,   side,     [height(0.30, 0.06), height_dev(0.12, 0.04), area(0.8, 0.3)],    [at(right), faces(right), relation(below), opposites([left_side])]).

vertex(bed,  leg1,       leg,        leg,      [height(0.30, 0.15), height_dev(0.10, 0.08), area(0.035, 0.03)], [relation(under)]).
vertex(bed,  leg2,       leg,        leg,      [height(0.30, 0.15), height_dev(0.10, 0.08), area(0.035, 0.03)], [relation(under)]).
vertex(bed,  leg3,       leg,        leg,      [height(0.30, 0.15), height_dev(0.10, 0.08), area(0.035, 0.03)], [relation(under)]).
vertex(bed,  leg4,       leg,        leg,      [height(0.30, 0.15), height_dev(0.10, 0.08), area(0.035, 0.03)], [relation(under)]).

edge(bed, mattress, headboard).
edge(bed, mattress, foot).
edge(bed, mattress, left_side).
edge(bed, mattress, right_side).
edge(bed, foot, left_side).
edge(bed, foot, right_side).
edge(bed, mattress, leg1).
edge(bed, mattress, leg2).
edge(bed, mattress, leg3).
edge(bed, mattress, leg4).
