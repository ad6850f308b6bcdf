/*  Tests of the SWI-Prolog binding (foreign/src/binding) and library(domus).

    Run:  DOMUS_LIB_DIR=build/lib scripts/run-plunit tests/prolog/test_bindings.plt
    (ctest does this with DOMUS_LIB_DIR=<build>/lib.)
*/
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(error)).
:- use_module(library(filesex)).
:- use_module(library(readutil)).
:- use_module(library(process)).

:- dynamic test_root/1.
:- prolog_load_context(directory, Dir),          % <root>/tests/prolog
   file_directory_name(Dir, Tests),
   file_directory_name(Tests, Root),
   retractall(test_root(_)),
   assertz(test_root(Root)),
   atomic_list_concat([Root, prolog], /, Lib),
   (   user:file_search_path(library, Lib)
   ->  true
   ;   asserta(user:file_search_path(library, Lib))
   ).
:- use_module(library(domus)).

                 /*******************************
                 *           HELPERS            *
                 *******************************/

repo_file(Rel, Path) :-
    test_root(Root),
    atomic_list_concat([Root, Rel], /, Path).

office_path(P) :- repo_file('data/pcl/office1.pcd', P).
depth_path(P)  :- repo_file('data/open3d/icl_livingroom_depth_00000.png', P).

:- dynamic cached/2.

% The office cloud and its default scene are computed once.
office_cloud(C) :-
    (   cached(office, C0)
    ->  C = C0
    ;   office_path(P),
        domus_load_cloud(P, C0),
        assertz(cached(office, C0)),
        C = C0
    ).

office_scene(S) :-
    (   cached(scene, S0)
    ->  S = S0
    ;   office_cloud(C),
        domus_scene(C, S0, []),
        assertz(cached(scene, S0)),
        S = S0
    ).

office_components(Cs) :-
    office_scene(scene(_, _, Cs, _)).

% A fresh directory for temporary files of this run.
:- dynamic tmp_dir/1.
test_tmp_dir(Dir) :-
    (   tmp_dir(Dir)
    ->  true
    ;   tmp_file(domus_plt, Dir),
        make_directory(Dir),
        assertz(tmp_dir(Dir))
    ).

tmp_path(Name, Path) :-
    test_tmp_dir(Dir),
    directory_file_path(Dir, Name, Path).

write_file(Name, Text, Path) :-
    tmp_path(Name, Path),
    setup_call_cleanup(open(Path, write, S), write(S, Text), close(S)).

pcd_header(Fields, N, Header) :-
    format(string(Header),
           "# .PCD v0.7 - Point Cloud Data file format~n\c
            VERSION 0.7~nFIELDS ~w~nSIZE 4 4 4~nTYPE F F F~nCOUNT 1 1 1~n\c
            WIDTH ~d~nHEIGHT 1~nVIEWPOINT 0 0 0 1 0 0 0~nPOINTS ~d~nDATA ascii~n",
           [Fields, N, N]).

% An unorganized ascii PCD of N points on a 10 x N/10 grid, 1 cm apart, at z = 1.
small_pcd(Name, N, Path) :-
    pcd_header('x y z', N, H),
    findall(Line,
            ( between(1, N, I),
              X is (I mod 10) * 0.01, Y is (I // 10) * 0.01,
              format(string(Line), "~4f ~4f 1.0~n", [X, Y]) ),
            Lines),
    atomic_list_concat([H|Lines], Text),
    write_file(Name, Text, Path).

byte_prefix(From, Bytes, Name, Path) :-
    tmp_path(Name, Path),
    setup_call_cleanup(
        open(From, read, In, [type(binary)]),
        setup_call_cleanup(
            open(Path, write, Out, [type(binary)]),
            copy_stream_data(In, Out, Bytes),
            close(Out)),
        close(In)).

is_float_list(L, N) :-
    is_list(L), length(L, N), maplist(float, L).

cleanup_tmp :-
    (   retract(tmp_dir(Dir))
    ->  catch(delete_directory_and_contents(Dir), _, true)
    ;   true
    ).

% Whether file permissions are enforced for this process (not so for root).
permissions_enforced :-
    write_file('unreadable.pcd', "x", P),
    chmod(P, 0),
    \+ catch(setup_call_cleanup(open(P, read, S), true, close(S)), _, fail).

                 /*******************************
                 *            LOADING           *
                 *******************************/

:- begin_tests(domus_load, [cleanup(cleanup_tmp)]).

test(office_properties, Props == [ points(307200), valid_points(254456), organized(true),
                                   width(640), height(480), has_rgb(true),
                                   has_label(false), source(P) ]) :-
    office_path(P),
    domus_load_cloud(P, C),
    findall(Prop, domus_cloud_property(C, Prop), Props).

test(is_cloud) :-
    office_cloud(C),
    assertion(domus_is_cloud(C)),
    assertion(blob(C, domus_cloud)),
    assertion(is_of_type(domus_cloud, C)),
    assertion(\+ domus_is_cloud(foo)),
    assertion(\+ domus_is_cloud(_)),
    assertion(\+ domus_is_cloud("text")),
    assertion(\+ domus_is_cloud(f(x))),
    assertion(\+ is_of_type(domus_cloud, 42)).

test(write_form) :-
    office_cloud(C),
    format(string(S), "~w", [C]),
    assertion(sub_string(S, 0, _, _, "<domus_cloud>(0x")),
    assertion(sub_string(S, _, _, 0, ", 640x480, 254456 valid)")),
    format(string(Q), "~q", [C]),
    assertion(Q == S),
    format(string(Pr), "~p", [C]),
    assertion(Pr == S).

test(property_lookup, [N, W, Src] == [254456, 640, P]) :-
    office_path(P),
    office_cloud(C),
    domus_cloud_property(C, valid_points(N)),
    domus_cloud_property(C, width(W)),
    domus_cloud_property(C, source(Src)).

test(property_wrong_value, fail) :-
    office_cloud(C),
    domus_cloud_property(C, width(641)).

test(property_unknown, throws(error(domain_error(domus_cloud_property, colour(_)), _))) :-
    office_cloud(C),
    domus_cloud_property(C, colour(_)).

test(string_path, [N, Src] == [254456, P]) :-
    office_path(P),
    atom_string(P, S),
    domus_load_cloud(S, C),
    domus_cloud_property(C, valid_points(N)),
    domus_cloud_property(C, source(Src)).

test(two_loads_two_blobs) :-
    office_path(P),
    domus_load_cloud(P, C1),
    domus_load_cloud(P, C2),
    assertion(C1 \== C2).

% Valid-pixel counts of the ICL-NUIM depth image were checked independently by decoding the
% PNG in Python (zlib + PNG unfiltering): 267129 pixels are non-zero; all are <= 2702 (mm).
test(depth_png_defaults, Props == [ points(307200), valid_points(267129), organized(true),
                                    width(640), height(480), has_rgb(false),
                                    has_label(false), source(P) ]) :-
    depth_path(P),
    domus_load_cloud(P, C),
    findall(Prop, domus_cloud_property(C, Prop), Props).

test(depth_png_max_depth, N == 84025) :-          % 0 < value <= 1500
    depth_path(P),
    domus_load_cloud(P, C, [fx(525), fy(525.0), cx(319.5), cy(239.5), max_depth(1.5005)]),
    domus_cloud_property(C, valid_points(N)).

% The defaults are a 640 x 480 Kinect's: with the principal point moved to (100, 100), this
% 640 x 480 image's centre (319.5, 239.5) is more than a quarter of its width away from it.
test(depth_png_intrinsics_of_another_size, throws(error(domain_error(cx, _), _))) :-
    depth_path(P),
    domus_load_cloud(P, _, [cx(100), cy(100)]).

test(depth_png_encodings, [Mm, Tum, Scale] == [4828, 84025, 5185]) :-
    depth_path(P),
    domus_load_cloud(P, C1, [depth_encoding(mm), max_depth(0.9995)]),   % value < 1000
    domus_load_cloud(P, C2, [depth_encoding(tum), max_depth(0.3001)]),  % value <= 1500
    domus_load_cloud(P, C3, [depth_encoding(scale), depth_scale(0.01), max_depth(10.005)]),
    domus_cloud_property(C1, valid_points(Mm)),
    domus_cloud_property(C2, valid_points(Tum)),
    domus_cloud_property(C3, valid_points(Scale)).

test(load_options_first_wins, N == 84025) :-
    depth_path(P),
    domus_load_cloud(P, C, [max_depth = 1.5005, max_depth(0.5)]),
    domus_cloud_property(C, valid_points(N)).

test(load_options_checked_for_pcd,
     throws(error(domain_error(domus_load_option, colour(red)), _))) :-
    office_path(P),
    domus_load_cloud(P, _, [colour(red)]).

test(unorganized, Props == [ points(100), valid_points(100), organized(false), width(100),
                             height(1), has_rgb(false), has_label(false), source(P) ]) :-
    small_pcd('small.pcd', 100, P),
    domus_load_cloud(P, C),
    findall(Prop, domus_cloud_property(C, Prop), Props).

test(ply, Props == [ points(3), valid_points(3), organized(false), width(3), height(1),
                     has_rgb(false), has_label(false), source(P) ]) :-
    write_file('three.ply',
               "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n\c
                property float y\nproperty float z\nend_header\n\c
                1 2 3\n4 5 6\n7 8 9\n",
               P),
    domus_load_cloud(P, C),
    findall(Prop, domus_cloud_property(C, Prop), Props).

test(non_ascii_path, [condition(current_prolog_flag(encoding, utf8)), true([N, Src] == [100, P])]) :-
    small_pcd('wohnzimmer_\u00fc_\u5ba4.pcd', 100, P),
    domus_load_cloud(P, C),
    domus_cloud_property(C, valid_points(N)),
    domus_cloud_property(C, source(Src)).

test(non_ascii_missing, [condition(current_prolog_flag(encoding, utf8)),
                         throws(error(existence_error(file, P), _))]) :-
    tmp_path('fehlt_\u00fc.pcd', P),
    domus_load_cloud(P, _).

:- end_tests(domus_load).

                 /*******************************
                 *         LOAD ERRORS          *
                 *******************************/

:- begin_tests(domus_load_errors, [cleanup(cleanup_tmp)]).

test(missing_file, throws(error(existence_error(file, P), context(domus_load_cloud/2, _)))) :-
    repo_file('data/pcl/no_such_file.pcd', P),
    domus_load_cloud(P, _).

test(missing_file_string_path, throws(error(existence_error(file, P), _))) :-
    repo_file('data/pcl/no_such_file.pcd', P),
    atom_string(P, S),
    domus_load_cloud(S, _).

test(missing_png, throws(error(existence_error(file, P), context(domus_load_cloud/3, _)))) :-
    repo_file('data/open3d/no_such_file.png', P),
    domus_load_cloud(P, _, []).

test(path_integer, throws(error(type_error(text, 42), _))) :-
    domus_load_cloud(42, _).

test(path_compound, throws(error(type_error(text, f(x)), _))) :-
    domus_load_cloud(f(x), _).

test(path_unbound, throws(error(instantiation_error, _))) :-
    domus_load_cloud(_, _).

test(directory, throws(error(domain_error(cloud_file, D), _))) :-
    test_root(D),
    domus_load_cloud(D, _).

test(unsupported_extension, throws(error(domain_error(cloud_file, P), _))) :-
    write_file('points.xyz', "1 2 3\n", P),
    domus_load_cloud(P, _).

test(corrupt_pcd, throws(error(domain_error(cloud_file, P), context(_, Msg)))) :-
    write_file('junk.pcd', "this is not a point cloud\n", P),
    catch(domus_load_cloud(P, _), E, true),
    E = error(_, context(_, Msg)),
    assertion(string(Msg)),
    throw(E).

test(truncated_pcd, throws(error(domain_error(cloud_file, P), _))) :-
    office_path(Office),
    byte_prefix(Office, 3000, 'truncated.pcd', P),
    domus_load_cloud(P, _).

test(corrupt_png, throws(error(domain_error(cloud_file, P), _))) :-
    write_file('junk.png', "not a png\n", P),
    domus_load_cloud(P, _).

test(truncated_png, throws(error(domain_error(cloud_file, P), _))) :-
    depth_path(Depth),
    byte_prefix(Depth, 500, 'truncated.png', P),
    domus_load_cloud(P, _).

% Every point invalid (NaN or the origin): no valid point.
test(empty_cloud_all_invalid, throws(error(domain_error(non_empty_cloud, P), _))) :-
    pcd_header('x y z', 3, H),
    atomic_list_concat([H, "nan nan nan\n0 0 0\nnan 1 2\n"], Text),
    write_file('invalid.pcd', Text, P),
    domus_load_cloud(P, _).

% A PCD whose header declares zero points is an empty cloud.
test(empty_cloud_zero_points, throws(error(domain_error(non_empty_cloud, P), _))) :-
    pcd_header('x y z', 0, H),
    write_file('empty.pcd', H, P),
    domus_load_cloud(P, _).

test(unreadable, [ condition(permissions_enforced),
                   throws(error(permission_error(open, source_sink, P), _)) ]) :-
    tmp_path('unreadable.pcd', P),
    domus_load_cloud(P, _).

test(unknown_load_option, throws(error(domain_error(domus_load_option, focal(1)), _))) :-
    depth_path(P),
    domus_load_cloud(P, _, [focal(1)]).

test(unknown_load_option_atom, throws(error(domain_error(domus_load_option, fast), _))) :-
    depth_path(P),
    domus_load_cloud(P, _, [fast]).

test(load_options_not_list, throws(error(type_error(list, fx(1)), _))) :-
    depth_path(P),
    domus_load_cloud(P, _, fx(1)).

test(load_option_unbound, throws(error(instantiation_error, _))) :-
    depth_path(P),
    domus_load_cloud(P, _, [fx(_)]).

% the depth options' ranges hold for every file, as documented (a PCD took fx(1e7))
test(fx_out_of_range_for_a_pcd, throws(error(domain_error(fx, _), context(domus_load_cloud/3, _)))) :-
    office_path(P),
    domus_load_cloud(P, _, [fx(1.0e7)]).

test(fx_not_number, throws(error(type_error(float, abc), _))) :-
    depth_path(P),
    domus_load_cloud(P, _, [fx(abc)]).

test(fx_zero, throws(error(domain_error(fx, 0), context(domus_load_cloud/3, _)))) :-
    depth_path(P),
    domus_load_cloud(P, _, [fx(0)]).

% a focal length below a pixel made every ray's direction overflow: a cloud with no valid point
test(fx_below_a_pixel, throws(error(domain_error(fx, 1.0e-320), context(domus_load_cloud/3, _)))) :-
    depth_path(P),
    domus_load_cloud(P, _, [fx(1.0e-320)]).

test(cy_not_finite, throws(error(domain_error(cy, Inf), _))) :-
    Inf is inf,
    depth_path(P),
    domus_load_cloud(P, _, [cy(Inf)]).

test(depth_encoding_unknown, throws(error(domain_error(depth_encoding, kinect), _))) :-
    depth_path(P),
    domus_load_cloud(P, _, [depth_encoding(kinect)]).

test(depth_encoding_type, throws(error(type_error(atom, 1), _))) :-
    depth_path(P),
    domus_load_cloud(P, _, [depth_encoding(1)]).

test(depth_scale_negative, throws(error(domain_error(depth_scale, -0.001), _))) :-
    depth_path(P),
    domus_load_cloud(P, _, [depth_encoding(scale), depth_scale(-0.001)]).

% as on the CLI (--depth-scale is required with --depth-encoding scale)
test(depth_scale_missing, throws(error(domain_error(domus_load_option, _), _))) :-
    depth_path(P),
    domus_load_cloud(P, _, [depth_encoding(scale)]).

% every depth underflows to 0 in float: no valid point, at load time
test(depth_scale_underflow, throws(error(domain_error(non_empty_cloud, _), _))) :-
    depth_path(P),
    domus_load_cloud(P, _, [depth_encoding(scale), depth_scale(1.0e-320)]).

:- end_tests(domus_load_errors).

                 /*******************************
                 *          EXTRACTION          *
                 *******************************/

:- begin_tests(domus_extract).

component_shape(component(Id, Type, Props)) :-
    atom(Id),
    memberchk(Type, [horizontal, vertical, leg]),
    sub_atom(Id, 0, 1, _, Letter),
    type_letter(Type, Letter),
    sub_atom(Id, 1, _, 0, Digits),
    atom_number(Digits, Index), integer(Index), Index >= 0,
    is_list(Props),
    maplist([P, N]>>functor(P, N, 1), Props, Names),
    expected_names(Type, Names),
    memberchk(points(NP), Props), integer(NP), NP > 0,
    memberchk(height(H), Props), float(H),
    memberchk(height_dev(D), Props), float(D), D >= 0,
    memberchk(area(A), Props), float(A), A > 0,
    memberchk(center(point(X, Y, Z)), Props), maplist(float, [X, Y, Z]),
    memberchk(z_min(Z0), Props), float(Z0),
    memberchk(z_max(Z1), Props), float(Z1),
    Z0 =< H, H =< Z1, Z0 =< Z, Z =< Z1,
    abs(Z - H) < 1e-9,                          % height is the mean z
    memberchk(pca_values(Vs), Props), is_float_list(Vs, 3),
    Vs = [V1, V2, V3], V1 >= V2, V2 >= V3, V3 >= -1e-12,
    memberchk(pca_vectors(Rows), Props), length(Rows, 3),
    forall(member(R, Rows),
           ( is_float_list(R, 3),
             foldl([E, S0, S]>>(S is S0 + E*E), R, 0.0, N2),
             abs(N2 - 1) < 1e-6 )),
    memberchk(footprint(FP), Props), is_list(FP), length(FP, NF), NF >= 3,
    forall(member(P, FP), ( P = PX-PY, float(PX), float(PY) )),
    (   Type == horizontal
    ->  true
    ;   memberchk(normal_xy(NX-NY), Props), float(NX), float(NY),
        abs(NX*NX + NY*NY - 1) < 1e-6
    ).

type_letter(horizontal, h).
type_letter(vertical, v).
type_letter(leg, l).

expected_names(horizontal, [points, height, height_dev, area, center, z_min, z_max,
                            pca_values, pca_vectors, footprint]).
expected_names(Type, [points, height, height_dev, area, center, z_min, z_max,
                      pca_values, pca_vectors, footprint, normal_xy, top_cut, top_hidden]) :-
    Type \== horizontal.

type_rank(horizontal, 0).
type_rank(vertical, 1).
type_rank(leg, 2).

test(shape) :-
    office_components(Cs),
    assertion(Cs \== []),
    forall(member(C, Cs), assertion(component_shape(C))).

test(order_and_ids) :-
    office_components(Cs),
    maplist([component(_, T, _), R]>>type_rank(T, R), Cs, Ranks),
    assertion(msort(Ranks, Ranks)),
    forall(member(T, [horizontal, vertical, leg]),
           ( findall(Id, member(component(Id, T, _), Cs), Ids),
             length(Ids, N), N1 is N - 1,
             type_letter(T, L),
             findall(E, (between(0, N1, I), atom_concat(L, I, E)), Expected),
             assertion(Ids == Expected) )).

test(desk_height) :-
    office_components(Cs),
    findall(H, ( member(component(_, horizontal, Ps), Cs),
                 memberchk(height(H), Ps),
                 H >= 0.6, H =< 0.85 ),
            Hs),
    assertion(Hs \== []).

test(scene) :-
    office_scene(scene(T, Method, Cs, Timing)),
    assertion(is_float_list(T, 16)),
    assertion(append(_, [0.0, 0.0, 0.0, 1.0], T)),
    assertion(memberchk(Method, [estimated_optical, estimated_zup])),
    assertion(is_list(Cs)),
    assertion(Timing = [levelling-_|_]),
    assertion(last(Timing, total-_)),
    forall(member(Stage-Ms, Timing), assertion((atom(Stage), float(Ms), Ms >= 0))),
    memberchk(levelling-L, Timing),
    memberchk(total-Total, Timing),
    assertion(Total >= L).

test(extract_equals_scene_components, Cs == Cs0) :-
    office_cloud(C),
    office_components(Cs0),
    domus_extract(C, Cs, []).

test(defaults_roundtrip, Cs == Cs0) :-
    office_cloud(C),
    office_components(Cs0),
    domus_default_options(extract, Defaults),
    domus_extract(C, Cs, Defaults).

test(default_options_of_another_kind,
     throws(error(domain_error(oneof([extract, load]), foo), context(domus_default_options/2, _)))) :-
    domus_default_options(foo, _).

test(default_option_names) :-
    domus_default_options(extract, Ex),
    domus_default_options(load, Ld),
    maplist([O, N]>>functor(O, N, 1), Ex, ExNames0),
    maplist([O, N]>>functor(O, N, 1), Ld, LdNames0),
    msort([transform, camera_height, pitch|ExNames0], ExNames),
    msort(LdNames0, LdNames),
    findall(N, domus:option_spec(extract, N, _, _, _), SpecEx0), msort(SpecEx0, SpecEx),
    findall(N, domus:option_spec(load, N, _, _, _), SpecLd0), msort(SpecLd0, SpecLd),
    assertion(ExNames == SpecEx),
    subtract(SpecLd, [millimetres, millimeters], SpecLd1),
    assertion(LdNames == SpecLd1),
    assertion(memberchk(floor_cut(0.1), Ex)),
    assertion(memberchk(frame(auto), Ex)),
    assertion(memberchk(indices(false), Ex)),
    assertion(memberchk(depth_encoding(mm), Ld)).

test(given_transform, [Method, Cs] == [given, Cs0]) :-
    office_cloud(C),
    office_scene(scene(T, _, Cs0, _)),
    domus_scene(C, scene(_, Method, Cs, _), [transform(T)]).

test(camera_height_pitch, [Method, Tz] == [height_pitch, 1.1]) :-
    office_cloud(C),
    domus_scene(C, scene(T, Method, Cs, _), [camera_height(1.1), pitch(20)]),
    nth0(11, T, Tz),
    assertion(is_list(Cs)).

test(frame_base, [Method, T] == [identity, [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0,
                                             0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]]) :-
    office_cloud(C),
    domus_scene(C, scene(T, Method, _, _), [frame(base)]).

test(indices) :-
    office_cloud(C),
    office_components(Cs0),
    domus_extract(C, Cs, [indices(true)]),
    assertion(length(Cs, _)),
    length(Cs0, N0),
    assertion(length(Cs, N0)),
    forall(member(component(Id, _, Ps), Cs),
           ( memberchk(points(N), Ps),
             memberchk(indices(Is), Ps),
             assertion(length(Is, N)),
             assertion(forall(member(I, Is), (integer(I), I >= 0, I < 307200))),
             sort(Is, Unique), assertion(length(Unique, N)),
             memberchk(component(Id, _, Ps0), Cs0),
             assertion(\+ memberchk(indices(_), Ps0)),
             subtract(Ps, [indices(_)], PsNoIdx),
             assertion(PsNoIdx == Ps0) )).

test(option_forms_and_first_wins, Cs == Cs0) :-
    office_cloud(C),
    office_components(Cs0),
    domus_extract(C, Cs, [floor_cut = 0.1, floor_cut(1.5), height_bin(0.01), cell(0.02)]).

test(integer_for_float, Cs == Cs0) :-
    office_cloud(C),
    domus_extract(C, Cs0, [horizontal_dominance(1.0), max_range(15.0)]),
    domus_extract(C, Cs, [horizontal_dominance(1), max_range(15)]).

test(options_change_result) :-
    office_cloud(C),
    office_components(Cs0),
    domus_extract(C, Cs, [min_horizontal_points(1000000), min_vertical_points(1000000),
                          min_leg_points(1000000)]),
    assertion(Cs0 \== []),
    assertion(Cs == []).

test(component_property) :-
    office_components([C|_]),
    C = component(Id, Type, Props),
    assertion(domus_component_property(C, id(Id))),
    assertion(domus_component_property(C, type(Type))),
    memberchk(height(H), Props),
    assertion(domus_component_property(C, height(H))),
    findall(P, domus_component_property(C, P), All),
    assertion(All == [id(Id), type(Type)|Props]).

test(component_property_missing, fail) :-
    office_components(Cs),
    member(C, Cs),
    C = component(_, horizontal, _),
    !,
    domus_component_property(C, normal_xy(_)).

test(component_property_unknown,
     throws(error(domain_error(domus_component_property, colour(_)), _))) :-
    office_components([C|_]),
    domus_component_property(C, colour(_)).

test(component_property_not_component, throws(error(type_error(domus_component, foo), _))) :-
    domus_component_property(foo, height(_)).

test(component_property_unbound, throws(error(instantiation_error, _))) :-
    domus_component_property(_, height(_)).

:- end_tests(domus_extract).

                 /*******************************
                 *    OPTIONS AND CORE TABLE    *
                 *******************************/

:- begin_tests(domus_option_table).

% The options of domus_extract/3 that are not parameters of the core.
own_extract_option(frame).
own_extract_option(transform).
own_extract_option(camera_height).
own_extract_option(pitch).
own_extract_option(indices).

% doc_bullet(-Names, -Text): each bullet "- name(+X), ...: text" of the options list in the
% pldoc comment of domus_extract/3 (read from prolog/domus.pl), with the option names it
% documents and its whole text (continuation lines joined).
doc_bullet(Names, Text) :-
    repo_file('prolog/domus.pl', File),
    read_file_to_string(File, Source, []),
    sub_string(Source, Start, _, _, "%!  domus_extract("),
    sub_string(Source, Start, _, 0, FromDoc),
    sub_string(FromDoc, End, _, _, "\ndomus_extract("), !,
    sub_string(FromDoc, 0, End, _, Doc),
    split_string(Doc, "\n", "", Lines),
    bullets(Lines, Bullets),
    member(Text, Bullets),
    bullet_names(Text, Names),
    Names \== [].

bullets([], []).
bullets([L|Ls], [B|Bs]) :-
    string_concat("%     - ", First, L),
    !,
    continuation(Ls, Cont, Rest),
    atomic_list_concat([First|Cont], ' ', A),
    atom_string(A, B),
    bullets(Rest, Bs).
bullets([_|Ls], Bs) :-
    bullets(Ls, Bs).

continuation([L|Ls], [C|Cs], Rest) :-
    string_concat("%       ", C0, L),
    !,
    normalize_space(string(C), C0),
    continuation(Ls, Cs, Rest).
continuation(Ls, [], Ls).

% The names N of "N(+" before the bullet's first ": ".
bullet_names(Text, Names) :-
    (   sub_string(Text, Colon, _, _, ": ")
    ->  sub_string(Text, 0, Colon, _, Head)
    ;   Head = Text
    ),
    findall(N,
            ( sub_string(Head, B, _, A, "(+"),
              sub_string(Head, 0, B, _, Before),
              split_string(Before, " ,", " ,", Parts),
              last(Parts, NS),
              NS \== "",
              atom_string(N, NS),
              A >= 0
            ),
            Names).

documented_options(Names) :-
    findall(N, (doc_bullet(Ns, _), member(N, Ns)), Names0),
    msort(Names0, Names).

% The defaults a bullet states ("Default V." or "Defaults V1 and V2."), as terms.
bullet_defaults(Text, Values) :-
    (   sub_string(Text, B, _, _, "Defaults ")
    ->  sub_string(Text, B, _, 0, S0), string_concat("Defaults ", S1, S0)
    ;   sub_string(Text, B, _, _, "Default ")
    ->  sub_string(Text, B, _, 0, S0), string_concat("Default ", S1, S0)
    ),
    !,
    (   sub_string(S1, E, _, _, ".  ") -> true
    ;   string_concat(S2, ".", S1), string_length(S2, E)
    ),
    sub_string(S1, 0, E, _, Vs),
    split_string(Vs, "", " ", [Vs1]),
    atomic_list_concat(Parts, ' and ', Vs1),
    maplist(default_value, Parts, Values).

default_value(P, V) :-
    atom_string(P, S),
    split_string(S, "", "` ", [S1]),
    (   number_string(V, S1) -> true ; atom_string(V, S1) ).

test(table_kinds) :-
    domus:'$domus_params'(Params),
    assertion(Params \== []),
    forall(member(P, Params),
           ( assertion(P = param(_, _, _, _)),
             P = param(Name, Kind, Unit, Default),
             assertion(atom(Name)),
             assertion(string(Unit)),
             assertion(memberchk(Kind, [real, int, size, bool])),
             (   Kind == real -> assertion(float(Default))
             ;   Kind == bool -> assertion(memberchk(Default, [true, false]))
             ;   assertion(integer(Default))
             )
           )),
    assertion(memberchk(param(floor_cut, real, "m", 0.1), Params)),
    assertion(memberchk(param(min_horizontal_area, real, "m^2", _), Params)),
    assertion(memberchk(param(prior_cone, real, "deg", 50.0), Params)),
    assertion(memberchk(param(cluster_gap_cells, int, "cells", _), Params)),
    assertion(memberchk(param(min_leg_points, size, "", _), Params)),
    assertion(memberchk(param(adapt_density, bool, "", true), Params)),
    assertion(\+ memberchk(param(keep_indices, _, _, _), Params)).

% The extract options are the core's table plus the library's own, no more, no less.
test(options_are_table_plus_own) :-
    domus:'$domus_params'(Params),
    findall(N, member(param(N, _, _, _), Params), TableNames),
    findall(N, own_extract_option(N), Own),
    append(Own, TableNames, All0), msort(All0, All),
    findall(N, domus:option_spec(extract, N, _, _, _), Spec0), msort(Spec0, Spec),
    assertion(Spec == All),
    forall(member(param(N, Kind, Unit, _), Params),
           ( domus:option_spec(extract, N, Type, Range, SpecUnit),
             assertion(Range == any),           % ranges are the core's
             assertion(SpecUnit == Unit),
             assertion(memberchk(Kind-Type, [real-float, int-integer, size-integer, bool-bool]))
           )).

% The pldoc of domus_extract/3 documents exactly the options, each table parameter with its
% unit as "[Unit]" and its default as in the core.
test(documented_options_match_table) :-
    documented_options(Doc),
    domus:'$domus_params'(Params),
    findall(N, member(param(N, _, _, _), Params), TableNames),
    findall(N, own_extract_option(N), Own),
    append(Own, TableNames, All0), msort(All0, All),
    assertion(Doc == All),
    forall(( doc_bullet(Names, Text), member(N, Names),
             memberchk(param(N, _, Unit, _), Params), Unit \== "" ),
           ( format(string(U), "[~w]", [Unit]),
             assertion(sub_string(Text, _, _, _, U)) )),
    forall(( doc_bullet(Names, Text), Names = [N|_], memberchk(param(N, _, _, _), Params) ),
           ( assertion(bullet_defaults(Text, _)),
             bullet_defaults(Text, Values),
             assertion(same_length(Names, Values)),
             forall(nth0(I, Names, Ni),
                    ( nth0(I, Values, V),
                      memberchk(param(Ni, _, _, D), Params),
                      assertion(documented_default(Ni, V, D)) )) )).

% documented_default(+Name, +Documented, +Core)
documented_default(_, V, D) :-
    (   number(D)
    ->  number(V), abs(V - D) < 1.0e-9
    ;   V == D
    ).

:- end_tests(domus_option_table).

                 /*******************************
                 *       EXTRACTION ERRORS      *
                 *******************************/

:- begin_tests(domus_extract_errors, [cleanup(cleanup_tmp)]).

test(not_a_cloud, throws(error(type_error(domus_cloud, foo), context(domus_extract/3, _)))) :-
    domus_extract(foo, _, []).

test(not_a_cloud_scene, throws(error(type_error(domus_cloud, "cloud"), context(domus_scene/3, _)))) :-
    domus_scene("cloud", _, []).

test(not_a_cloud_compound, throws(error(type_error(domus_cloud, cloud(1)), _))) :-
    domus_extract(cloud(1), _, []).

test(cloud_unbound, throws(error(instantiation_error, _))) :-
    domus_extract(_, _, []).

test(property_not_a_cloud, throws(error(type_error(domus_cloud, 42), _))) :-
    domus_cloud_property(42, _).

test(unknown_option, throws(error(domain_error(domus_extract_option, colour(red)),
                                  context(domus_extract/3, Msg)))) :-
    office_cloud(C),
    catch(domus_extract(C, _, [colour(red)]), E, true),
    E = error(_, context(_, Msg)),
    assertion(sub_string(Msg, _, _, _, "floor_cut")),   % the message lists the known options
    throw(E).

test(unknown_option_atom, throws(error(domain_error(domus_extract_option, fast), _))) :-
    office_cloud(C),
    domus_extract(C, _, [fast]).

test(unknown_option_arity2, throws(error(domain_error(domus_extract_option, floor_cut(1, 2)), _))) :-
    office_cloud(C),
    domus_extract(C, _, [floor_cut(1, 2)]).

test(options_not_list, throws(error(type_error(list, floor_cut(0.1)), _))) :-
    office_cloud(C),
    domus_extract(C, _, floor_cut(0.1)).

test(options_unbound, throws(error(instantiation_error, _))) :-
    office_cloud(C),
    domus_extract(C, _, _).

test(options_partial, throws(error(instantiation_error, _))) :-
    office_cloud(C),
    domus_extract(C, _, [floor_cut(0.1)|_]).

test(option_unbound, throws(error(instantiation_error, _))) :-
    office_cloud(C),
    domus_extract(C, _, [_]).

test(float_type, throws(error(type_error(float, abc), context(domus_extract/3, _)))) :-
    office_cloud(C),
    domus_extract(C, _, [floor_cut(abc)]).

% a parameter left at its default that another one set puts out of bounds: its value is the
% culprit (it was the cloud)
test(derived_bound_names_the_default, throws(error(domain_error(vertical_gap, 0.06), _))) :-
    office_cloud(C),
    domus_extract(C, _, [cell(0.5)]).

% unbound numbers are instantiation errors (they were type_error(float, _))
test(unbound_transform_numbers, throws(error(instantiation_error, _))) :-
    office_cloud(C),
    length(T, 16),
    domus_extract(C, _, [transform(T)]).

% an integer beyond 64 bits has the right type and is out of range (was a type_error)
test(integer_beyond_64_bits, throws(error(domain_error(min_horizontal_points, X), _))) :-
    X is 10^23,
    office_cloud(C),
    domus_extract(C, _, [min_horizontal_points(X)]).

test(integer_type, throws(error(type_error(integer, 1.5), _))) :-
    office_cloud(C),
    domus_extract(C, _, [max_samples(1.5)]).

test(bool_type, throws(error(type_error(bool, yes), _))) :-
    office_cloud(C),
    domus_extract(C, _, [indices(yes)]).

test(frame_type, throws(error(type_error(atom, 1), _))) :-
    office_cloud(C),
    domus_extract(C, _, [frame(1)]).

test(frame_domain, throws(error(domain_error(frame, sideways), _))) :-
    office_cloud(C),
    domus_extract(C, _, [frame(sideways)]).

test(floor_cut_range, throws(error(domain_error(floor_cut, -1), context(domus_extract/3, _)))) :-
    office_cloud(C),
    domus_extract(C, _, [floor_cut(-1)]).

test(height_bin_range, throws(error(domain_error(height_bin, 0), _))) :-
    office_cloud(C),
    domus_extract(C, _, [height_bin(0)]).

test(max_samples_range, throws(error(domain_error(max_samples, 99), _))) :-
    office_cloud(C),
    domus_extract(C, _, [max_samples(99)]).

test(core_checked_camera_heights, throws(error(domain_error(min_camera_height, 2.0), _))) :-
    office_cloud(C),
    domus_extract(C, _, [min_camera_height(2.0), max_camera_height(1.0)]).

test(leg_cos_range, throws(error(domain_error(leg_min_vertical_cos, 1.5), _))) :-
    office_cloud(C),
    domus_scene(C, _, [leg_min_vertical_cos(1.5)]).

test(not_finite, throws(error(domain_error(cell, NaN), _))) :-
    NaN is nan,
    office_cloud(C),
    domus_extract(C, _, [cell(NaN)]).

% Ranges that involve two parameters are checked by the core; the error names the option.
test(core_checked_max_height, throws(error(domain_error(max_height, 0.05), _))) :-
    office_cloud(C),
    domus_extract(C, _, [max_height(0.05)]).

test(core_checked_vertical_gap, throws(error(domain_error(vertical_gap, 0.01), _))) :-
    office_cloud(C),
    domus_extract(C, _, [vertical_gap(0.01), cell(0.02)]).

test(transform_type, throws(error(type_error(list, identity), _))) :-
    office_cloud(C),
    domus_extract(C, _, [transform(identity)]).

test(transform_element_type, throws(error(type_error(float, a), _))) :-
    office_cloud(C),
    domus_extract(C, _, [transform([a, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1])]).

test(transform_length, throws(error(domain_error(transform, [1, 0, 0]), _))) :-
    office_cloud(C),
    domus_extract(C, _, [transform([1, 0, 0])]).

test(transform_not_rigid, throws(error(domain_error(transform, T), _))) :-
    T = [2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1],
    office_cloud(C),
    domus_extract(C, _, [transform(T)]).

test(transform_and_height, throws(error(domain_error(transform, T), _))) :-
    T = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1],
    office_cloud(C),
    domus_extract(C, _, [transform(T), camera_height(1.0)]).

test(pitch_without_height, throws(error(domain_error(pitch, 10), _))) :-
    office_cloud(C),
    domus_extract(C, _, [pitch(10)]).

test(camera_height_range, throws(error(domain_error(camera_height, 0), _))) :-
    office_cloud(C),
    domus_extract(C, _, [camera_height(0)]).

% The range is checked by the core; its message names the option as written (floor_cut, not
% the C++ floor_cut_m) and its unit.
test(error_message_is_string,
     [Msg-PI == "extraction parameter floor_cut must be in [0, 2) m"-(domus_scene/3)]) :-
    office_cloud(C),
    catch(domus_scene(C, _, [floor_cut(-1)]), error(_, context(PI, Msg)), true).

test(depth_message_names_the_option,
     [Msg == "depth image parameter max_depth must be > 0 [m], got -1"]) :-
    office_path(P),
    catch(domus_load_cloud(P, _, [max_depth(-1)]),
          error(domain_error(max_depth, -1), context(_, Msg)), true).

test(steep_share_range, throws(error(domain_error(steep_min_share, 1.5), context(domus_extract/3, _)))) :-
    office_cloud(C),
    domus_extract(C, _, [steep_min_share(1.5)]).

test(count_negative, throws(error(domain_error(min_leg_points, -3), context(domus_extract/3, _)))) :-
    office_cloud(C),
    domus_extract(C, _, [min_leg_points(-3)]).

test(int_out_of_range, throws(error(domain_error(closing_cells, 10000000000), _))) :-
    office_cloud(C),
    domus_extract(C, _, [closing_cells(10000000000)]).

test(table_option_bool_type, throws(error(type_error(bool, 1), _))) :-
    office_cloud(C),
    domus_extract(C, _, [adapt_density(1)]).

test(checkerboard_type, throws(error(type_error(bool, half), _))) :-
    office_cloud(C),
    domus_extract(C, _, [checkerboard(half)]).

% checkerboard(true), the default, reads only the pixels with row + column even: every index is
% one of them, and the desk top (the largest horizontal) keeps about half the points it has with
% checkerboard(false).
test(checkerboard_pixels) :-
    office_cloud(C),
    domus_extract(C, [component(_, horizontal, All)|_], [checkerboard(false)]),
    domus_extract(C, Cs, [indices(true)]),
    Cs = [component(_, horizontal, Half)|_],
    memberchk(points(N), All),
    memberchk(points(M), Half),
    assertion(abs(M - N / 2) =< 0.05 * N),
    forall(( member(component(_, _, Ps), Cs), memberchk(indices(Is), Ps), member(I, Is) ),
           assertion((I // 640 + I mod 640) mod 2 =:= 0)).

test(table_option_float_type, throws(error(type_error(float, near), _))) :-
    office_cloud(C),
    domus_extract(C, _, [leg_max_bottom(near)]).

test(table_option_core_range, throws(error(domain_error(leg_max_bottom, -0.1), _))) :-
    office_cloud(C),
    domus_extract(C, _, [leg_max_bottom(-0.1)]).

test(levelling_option_core_range, throws(error(domain_error(min_floor_contrast, 0.5), _))) :-
    office_cloud(C),
    domus_extract(C, _, [min_floor_contrast(0.5)]).

test(cpp_name_is_not_an_option, throws(error(domain_error(domus_extract_option, floor_cut_m(0.1)), _))) :-
    office_cloud(C),
    domus_extract(C, _, [floor_cut_m(0.1)]).

test(keep_indices_is_not_an_option, throws(error(domain_error(domus_extract_option, keep_indices(true)), _))) :-
    office_cloud(C),
    domus_extract(C, _, [keep_indices(true)]).

:- end_tests(domus_extract_errors).

                 /*******************************
                 *    OCCUPANCY: BAD ARGUMENTS   *
                 *******************************/

:- begin_tests(domus_occupancy_errors).

occupancy_plane(plane(point(2.9, 1.4, 0.81), normal(0, 0, 1), [2.5-1.2, 3.5-1.2, 3.5-1.8, 2.5-1.8])).

% a scaled matrix would give a grid of the wrong size: the matrix is the culprit, not the cloud
test(non_rigid_transform, throws(error(domain_error(transform, T), _))) :-
    office_path(P), domus_load_cloud(P, C),
    T = [2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1],
    occupancy_plane(Plane),
    domus_surface_occupancy(C, T, Plane, _, []).

% an option of another arity was dropped silently
test(option_of_two_arguments, throws(error(domain_error(domus_occupancy_option, cell(0.02, 3)), _))) :-
    office_path(P), domus_load_cloud(P, C),
    occupancy_plane(Plane),
    domus_surface_occupancy(C, [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1], Plane, _, [cell(0.02, 3)]).

% an unknown option is the culprit as written (it was the internal pair bogus-1)
test(unknown_occupancy_option, throws(error(domain_error(domus_occupancy_option, bogus(1)), _))) :-
    office_path(P), domus_load_cloud(P, C),
    occupancy_plane(Plane),
    domus_surface_occupancy(C, [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1], Plane, _, [bogus(1)]).

% a negative column count is named as such (the message blamed the row strings)
test(negative_grid_columns, [Msg == "occupancy grid: cols and rows must be >= 0"]) :-
    catch(domus_free_spot(occupancy_grid(0, 0, 0.02, -2, 2, ["..", ".."], 0.01), 0.01, _, []),
          error(domain_error(occupancy_grid, _), context(_, Msg)), true).

test(unbound_option, throws(error(instantiation_error, _))) :-
    office_path(P), domus_load_cloud(P, C),
    occupancy_plane(Plane),
    domus_surface_occupancy(C, [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1], Plane, _, [_]).

% a bad option or argument is the culprit, with its value (it was the cloud or the grid)
test(bad_option_is_the_culprit, throws(error(domain_error(plane_dev, -1), _))) :-
    office_path(P), domus_load_cloud(P, C),
    occupancy_plane(Plane),
    domus_surface_occupancy(C, [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1], Plane, _, [plane_dev(-1)]).

test(bad_plane_is_the_culprit) :-
    office_path(P), domus_load_cloud(P, C),
    T = [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1],
    Flat = plane(point(2.0, 1.4, 0.8), normal(0.0, 0.0, 0.0), [1.8-1.2, 2.2-1.2, 2.2-1.6]),
    catch(domus_surface_occupancy(C, T, Flat, _, []), E1, true),
    assertion(subsumes_term(error(domain_error(plane, Flat), _), E1)),
    Two = plane(point(2.0, 1.4, 0.8), normal(0.0, 0.0, 1.0), [1.8-1.2, 2.2-1.2]),
    catch(domus_surface_occupancy(C, T, Two, _, []), E2, true),
    assertion(subsumes_term(error(domain_error(polygon, [1.8-1.2, 2.2-1.2]), _), E2)).

test(bad_radius_is_the_culprit, throws(error(domain_error(radius, 0), _))) :-
    office_path(P), domus_load_cloud(P, C),
    occupancy_plane(Plane),
    domus_surface_occupancy(C, [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1], Plane, G, []),
    domus_free_spot(G, 0, _, []).

:- end_tests(domus_occupancy_errors).

                 /*******************************
                 *      GARBAGE COLLECTION      *
                 *******************************/

:- begin_tests(domus_gc, [cleanup(cleanup_tmp)]).

gc :-
    garbage_collect,
    garbage_collect_atoms.

live(N) :-
    gc,
    domus_live_clouds(N).

test(held_clouds_are_counted) :-
    small_pcd('gc.pcd', 100, P),
    live(N0),
    findall(C, (between(1, 50, _), domus_load_cloud(P, C)), Cs),
    live(N1),
    assertion(N1 >= N0 + 50),
    length(Cs, 50),
    forall(member(C, Cs), assertion(domus_cloud_property(C, valid_points(100)))).

% SWI-Prolog keeps the one or two atoms a thread released last from collection (a guard
% against races); so after dropping 50 clouds at most 2 of them may remain, and that number
% does not grow when 100 more are dropped: nothing leaks.
test(dropped_clouds_are_freed) :-
    small_pcd('gc.pcd', 100, P),
    live(N0),
    \+ \+ ( findall(C, (between(1, 50, _), domus_load_cloud(P, C)), Cs),
            length(Cs, 50) ),
    live(N1),
    assertion(N1 =< N0 + 2),
    forall(between(1, 50, _), domus_load_cloud(P, _)),
    \+ \+ ( findall(C, (between(1, 50, _), domus_load_cloud(P, C)), Cs2),
            length(Cs2, 50) ),
    live(N2),
    assertion(N2 =< N0 + 2).

test(kept_cloud_survives_gc, N == 254456) :-
    office_path(P),
    domus_load_cloud(P, C),
    gc,
    domus_cloud_property(C, valid_points(N)).

:- end_tests(domus_gc).

                 /*******************************
                 *     FINDING THE LIBRARY      *
                 *******************************/

% These tests start a child swipl on a copy of prolog/domus.pl, to check how it looks for
% domus_pl.so. The child inherits the environment (also LD_PRELOAD/ASAN_OPTIONS when the
% tests run under the sanitizers).

:- begin_tests(domus_library, [cleanup(cleanup_tmp)]).

loaded_library(Lib) :-
    current_foreign_library(Lib, _),
    file_base_name(Lib, Base),
    file_name_extension(domus_pl, _, Base),
    !.

% A fake pack: <Dir>/prolog/domus.pl, optionally <Dir>/lib/<arch>/domus_pl.so.
fake_pack(Name, WithLib, Dir) :-
    tmp_path(Name, Dir),
    directory_file_path(Dir, prolog, PlDir),
    make_directory_path(PlDir),
    repo_file('prolog/domus.pl', Src),
    directory_file_path(PlDir, 'domus.pl', Dst),
    copy_file(Src, Dst),
    (   WithLib == true
    ->  loaded_library(Lib),
        current_prolog_flag(arch, Arch),
        atomic_list_concat([Dir, lib, Arch], /, LibDir),
        make_directory_path(LibDir),
        file_base_name(Lib, Base),
        directory_file_path(LibDir, Base, LibDst),
        copy_file(Lib, LibDst)
    ;   true
    ).

run_child(Dir, Env, Goal, Status, Out, Err) :-
    directory_file_path(Dir, prolog, PlDir),
    format(atom(LibOpt), "library=~w", [PlDir]),
    environ_list(Env0),
    exclude([K=_]>>(memberchk(K, ['DOMUS_LIB_DIR'])), Env0, Env1),
    append(Env, Env1, EnvAll),
    process_create(path(swipl),
                   ['-q', '--on-error=status', '-p', LibOpt, '-g', Goal, '-t', halt],
                   [ environment(EnvAll), stdout(pipe(O)), stderr(pipe(E)), process(Pid) ]),
    read_string(O, _, Out), close(O),
    read_string(E, _, Err), close(E),
    process_wait(Pid, Status).

environ_list(Env) :-
    findall(K=V, ( member(K, ['PATH', 'HOME', 'LANG', 'LD_PRELOAD', 'ASAN_OPTIONS',
                              'LSAN_OPTIONS', 'UBSAN_OPTIONS']),
                   getenv(K, V) ),
            Env).

test(library_not_found) :-
    fake_pack(nolib, false, Dir),
    directory_file_path(Dir, empty_lib_dir, Empty),
    make_directory(Empty),
    run_child(Dir, ['DOMUS_LIB_DIR'=Empty], 'use_module(library(domus))', Status, _, Err),
    assertion(Status \== exit(0)),
    assertion(sub_string(Err, _, _, _, "existence_error")
             ; sub_string(Err, _, _, _, "foreign_library")),
    assertion(sub_string(Err, _, _, _, "cmake --build")),
    assertion(sub_string(Err, _, _, _, "DOMUS_LIB_DIR")).

test(library_in_pack_dir, Out == "254456") :-
    fake_pack(pack, true, Dir),
    office_path(P),
    format(atom(Goal),
           "use_module(library(domus)), domus_load_cloud(~q, C), \c
            domus_cloud_property(C, valid_points(N)), write(N)", [P]),
    run_child(Dir, [], Goal, Status, Out, Err),
    assertion(Status == exit(0)),
    assertion(Err == "").

test(env_dir_without_library_warns, Out == "254456") :-
    fake_pack(pack2, true, Dir),
    directory_file_path(Dir, empty_lib_dir, Empty),
    make_directory(Empty),
    office_path(P),
    format(atom(Goal),
           "use_module(library(domus)), domus_load_cloud(~q, C), \c
            domus_cloud_property(C, valid_points(N)), write(N)", [P]),
    run_child(Dir, ['DOMUS_LIB_DIR'=Empty], Goal, Status, Out, Err),
    assertion(Status == exit(0)),
    assertion(sub_string(Err, _, _, _, "DOMUS_LIB_DIR")).

:- end_tests(domus_library).
