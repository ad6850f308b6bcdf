% Chair: a seat, a backrest rising above it, four legs (core paper §3.2 and Fig. 10b).
%
% Category model (values = middle of the ordinary range, epsilon = half of it; metres, m2;
% see dining_table.pl for what the features measure and docs/models.md for the sources).
%
%   seat: 0.42-0.50 m high (dining and office chairs), 0.40x0.40 m to 0.50x0.50 m, the
%        back part often hidden by the backrest: 0.08-0.28 m2; upholstered: deviation
%        0-0.02 m.
%   backrest: from the seat to 0.80-1.00 m: mean z 0.60-0.76 m, deviation ~ 0.35-0.50 m
%        / sqrt(12) = 0.08-0.16 m, 0.40-0.48 m wide: 0.08-0.26 m2. It stands at the back and
%        is seen from every side (a thin board), so the chair has only its full graph.
%   legs: 0.10 m (floor cut) to ~0.42 m: mean z 0.20-0.32 m, deviation 0.06-0.12 m,
%        own-plane area 0.005-0.045 m2.

model(chair, [kind(category),
              description("chair: a seat 0.42-0.50 m high, a backrest above it, four legs")]).
main(chair, seat).

%      model  vertex    type        role      features                                                          placement
vertex(chair, seat,     horizontal, seat,     [height(0.46, 0.04), height_dev(0.010, 0.010), area(0.18, 0.10)],  [faces(up)]).
vertex(chair, backrest, vertical,   backrest, [height(0.68, 0.08), height_dev(0.12, 0.04), area(0.17, 0.09),
                                               center(-0.22, 0.0, 0.22, 0.25)],                                  [at(back), faces(any), relation(above)]).
vertex(chair, leg1,     leg,        leg,      [height(0.26, 0.06), height_dev(0.09, 0.03), area(0.025, 0.02)],   [relation(under)]).
vertex(chair, leg2,     leg,        leg,      [height(0.26, 0.06), height_dev(0.09, 0.03), area(0.025, 0.02)],   [relation(under)]).
vertex(chair, leg3,     leg,        leg,      [height(0.26, 0.06), height_dev(0.09, 0.03), area(0.025, 0.02)],   [relation(under)]).
vertex(chair, leg4,     leg,        leg,      [height(0.26, 0.06), height_dev(0.09, 0.03), area(0.025, 0.02)],   [relation(under)]).

edge(chair, seat, backrest).
edge(chair, seat, leg1).
edge(chair, seat, leg2).
edge(chair, seat, leg3).
edge(chair, seat, leg4).
