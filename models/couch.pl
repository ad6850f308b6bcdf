% Couch (sofa): seat cushions, a backrest above them, a front below them, a rear plane and
% two arms (core paper Fig. 12; earlier paper Fig. 6 and §3.4: "if the robot sees the rear
% plane ... he can not see the backrest or the front plane").
%
% Category model (values = middle of the ordinary range, epsilon = half of it; metres, m2;
% see dining_table.pl for what the features measure and docs/models.md for the sources).
%
%   legs: many couches stand on legs or feet; those taller than the floor cut (0.10 m) show
%        under the front or the arms: up to ~0.25 m, mean z 0.12-0.22 m, deviation 0-0.05 m,
%        own-plane area 0.002-0.03 m2. Their small area gives them little weight.
%   seat: cushion top 0.38-0.48 m; 2-seat 1.4x0.55 m (0.77 m2) to 3-seat 2.2x0.6 m
%        (1.3 m2), partly occluded: 0.4-1.6 m2; soft: deviation 0.005-0.035 m. The seat is
%        0.50-0.85 m deep (a deep lounge sofa ~0.9 m), so its plane is at most 1.0 m wide
%        (max_width, noise included); a bed's mattress, 0.8-1.8 m wide, is wider.
%   backrest: from the seat to 0.75-0.95 m: mean z 0.56-0.72 m, deviation 0.07-0.15 m,
%        1.4-2.2 m x 0.35-0.45 m: 0.4-1.2 m2. It stands at the back and faces the front.
%   front: the seat's base, 0.10 m (floor cut) to ~0.40 m (relation touching, not below:
%        the cushion's front face and an arm's edge often join it and reach above the seat): mean z 0.20-0.32 m, deviation
%        0.06-0.12 m, 0.25-1.05 m2.
%   rear: the back, from the floor cut to the top of the backrest: mean z 0.40-0.56 m,
%        deviation 0.17-0.27 m, 0.6-2.0 m2; opposite the backrest and the front.
%   arms: 0.55-0.70 m high, 0.8-0.95 m deep. Seen from the side, the outer face from the
%        floor cut up: mean z 0.30-0.44 m, deviation 0.11-0.19 m, 0.2-0.6 m2; seen from the
%        front, the inner face above the seat: mean z 0.48-0.58 m, deviation 0.03-0.08 m,
%        0.05-0.2 m2. Hence relation rising (the arm's top, 0.55-0.70 m, is always above the
%        seat, which a bed's side, ending at the mattress's top, is not) and height 0.33-0.57 m,
%        deviation 0.03-0.17 m, 0.05-0.6 m2. The left and right arms are opposite.

model(couch, [kind(category),
              description("couch: seat cushions 0.38-0.48 m high, backrest, front, rear and two arms")]).
main(couch, seat).

%      model  vertex     type        role      features                                                        placement
vertex(couch, seat,      horizontal, seat,     [height(0.43, 0.05), height_dev(0.020, 0.015), area(1.0, 0.6), max_width(1.0)],  [faces(up), front(long_side)]).
vertex(couch, backrest,  vertical,   backrest, [height(0.64, 0.08), height_dev(0.11, 0.04), area(0.8, 0.4)],    [at(back), faces(front), relation(above), opposites([rear])]).
vertex(couch, front,     vertical,   front,    [height(0.26, 0.06), height_dev(0.09, 0.03), area(0.65, 0.4)],   [at(front), faces(front), relation(touching), opposites([rear])]).
vertex(couch, rear,      vertical,   back,     [height(0.48, 0.08), height_dev(0.22, 0.05), area(1.3, 0.7)],    [at(back), faces(back), relation(across), opposites([backrest, front])]).
vertex(couch, left_arm,  vertical,   side,     [height(0.45, 0.12), height_dev(0.10, 0.07), area(0.32, 0.28)],  [at(left), faces(left), relation(rising), opposites([right_arm])]).
vertex(couch, right_arm, vertical,   side,     [height(0.45, 0.12), height_dev(0.10, 0.07), area(0.32, 0.28)],  [at(right), faces(right), relation(rising), opposites([left_arm])]).

vertex(couch, leg1,      leg,        leg,      [height(0.17, 0.05), height_dev(0.025, 0.025), area(0.016, 0.014)], [relation(under)]).
vertex(couch, leg2,      leg,        leg,      [height(0.17, 0.05), height_dev(0.025, 0.025), area(0.016, 0.014)], [relation(under)]).
vertex(couch, leg3,      leg,        leg,      [height(0.17, 0.05), height_dev(0.025, 0.025), area(0.016, 0.014)], [relation(under)]).
vertex(couch, leg4,      leg,        leg,      [height(0.17, 0.05), height_dev(0.025, 0.025), area(0.016, 0.014)], [relation(under)]).

edge(couch, seat, backrest).
edge(couch, seat, front).
edge(couch, seat, rear).
edge(couch, seat, left_arm).
edge(couch, seat, right_arm).
edge(couch, backrest, rear).
edge(couch, seat, leg1).
edge(couch, seat, leg2).
edge(couch, seat, leg3).
edge(couch, seat, leg4).
