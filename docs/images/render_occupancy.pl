% Renders docs/images/{learn40,office1}_occupancy.png (via PPM; docs/images/ppm2png.py converts):
%   DOMUS_LIB_DIR=build/lib swipl -q -p library=prolog -g t -t halt docs/images/render_occupancy.pl
%   python3 docs/images/ppm2png.py /tmp/learn40_occ.ppm docs/images/learn40_occupancy.png  (and office1)
:- use_module(library(domus)).
:- use_module(library(domus_map)).
:- use_module(library(domus_queries)).
:- use_module(library(domus_kb)).
% ppm(+Surface, +File): the occupancy grid of Surface, 8 px a cell, the glass spot as a blue disc.
ppm(S, File) :-
    map_surface(S, _, Props), memberchk(occupancy(G), Props),
    G = occupancy_grid(X0, Y0, Cell, Cols, Rows, Strs, _),
    once(place_for(glass, S, point(PX, PY, _))), object_radius(glass, R),
    K = 8, W is Cols*K, H is Rows*K,
    open(File, write, O, [type(binary)]),
    format(O, "P6~n~d ~d~n255~n", [W, H]),
    forall(between(1, H, Yi),
      ( Row is Rows - 1 - (Yi-1)//K, nth0(Row, Strs, Str), string_codes(Str, Cs),
        W1 is W-1, forall(between(0, W1, Xi),
          ( Col is Xi//K, nth0(Col, Cs, Code),
            X is X0 + (Xi+0.5)/K*Cell, Y is Y0 + (Row + 1 - ((Yi-1) mod K + 0.5)/K)*Cell,
            D is sqrt((X-PX)**2 + (Y-PY)**2),
            (   D =< R -> RGB = [40,90,230]
            ;   abs(D - R) < 0.25*Cell -> RGB = [0,0,120]
            ;   Code =:= 0'# -> RGB = [210,40,40]
            ;   Code =:= 0'? -> RGB = [170,170,170]
            ;   Code =:= 0'. -> RGB = [190,235,190]
            ;   RGB = [255,255,255] ),
            forall(member(B, RGB), put_byte(O, B)) )) )),
    close(O).
t :- domus_load_cloud('/work/shared/data/real/rgbd/mosd/learn40.pcd',C),
     domus_scene(C, scene(T0,_,_,_), []), T0 = [A,B,Cc,D,E,F,G,H,I,J,K,Tz0|R], Tz is Tz0+0.75, T=[A,B,Cc,D,E,F,G,H,I,J,K,Tz|R],
     perceive_cloud(C, identity, [scene([transform(T)])]), ppm(unknown_1, '/tmp/learn40_occ.ppm'),
     map_clear, use_module(queries/office_example), office_example:office_map, ppm(dining_table_1, '/tmp/office1_occ.ppm').
