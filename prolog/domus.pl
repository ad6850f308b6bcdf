:- module(domus,
          [ domus_load_cloud/2,         % +Path, -Cloud
            domus_load_cloud/3,         % +Path, -Cloud, +Options
            domus_is_cloud/1,           % @Term
            domus_cloud_property/2,     % +Cloud, ?Property
            domus_extract/3,            % +Cloud, -Components, +Options
            domus_scene/3,              % +Cloud, -Scene, +Options
            domus_component_property/2, % +Component, ?Property
            domus_default_options/2,    % ?Kind, -Options
            domus_live_clouds/1,        % -Count
            % knowledge base (issue 5): free space above surfaces
            domus_surface_occupancy/5,  % +Cloud, +Transform, +Plane, -Grid, +Options
            domus_free_spot/4,          % +Grid, +RadiusM, -Spot, +Options
            domus_clutter_blobs/2       % +Grid, -Blobs
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(shlib)).

/** <module> Domus: furniture components from one RGB-D view

This module is the Prolog face of the Domus C++ core.  It loads point clouds
(PCD, PLY) and 16-bit depth images (PNG), levels them into the robot's base
frame (x forward, y left, z up, floor at z = 0; metres) and extracts the
geometric components of furniture: horizontal planes, vertical planes and
legs, each with its features.

```
?- use_module(library(domus)).
?- domus_load_cloud('data/pcl/office1.pcd', Cloud),
   domus_extract(Cloud, Components, []),
   member(C, Components),
   domus_component_property(C, type(horizontal)),
   domus_component_property(C, height(H)).
```

Clouds are blobs of type `domus_cloud`, written as

```
<domus_cloud>(0x55d0c8a4f2a0, 640x480, 254456 valid)
```

(address, width x height, number of valid points).  They are reclaimed by
atom garbage collection once no term refers to them; there is no explicit
free.

## Errors {#domus-errors}

All predicates check their arguments before calling the C++ core and raise
ISO error terms of the form error(Formal, context(Predicate/Arity, Message)),
Message a string:

  - instantiation_error: an input argument or option value is unbound.
  - type_error(Type, Culprit): Type is one of `text` (a path that is not an
    atom or string), `list`, `float` (a number was expected), `integer`,
    `bool`, `atom`, `domus_cloud` (a cloud argument that is not a cloud
    blob) or `domus_component`.
  - domain_error(domus_load_option, Option), domain_error(domus_extract_option,
    Option): an option that is not documented for the predicate.
  - domain_error(Name, Value): option Name(Value) out of its range, e.g.
    domain_error(floor_cut, -1).  The same form is used when the core rejects
    a parameter.  When the core cannot level a cloud (no floor found) the
    error is domain_error(floor, Cloud).
  - existence_error(file, Path): the file does not exist.
  - permission_error(open, source_sink, Path): the file cannot be read.
  - domain_error(cloud_file, Path): the file is corrupt, truncated or of an
    unsupported type (only files ending in .pcd, .ply or .png are read); the context
    message says what is wrong.
  - domain_error(non_empty_cloud, Path): the file or cloud has no valid
    point (all points NaN, infinite or at the origin).
  - resource_error(memory), system_error: out of memory, an internal error.

Paths in error terms are atoms.

## The foreign library

The C++ part is the foreign library `domus_pl.so`.  It is searched in this
order:

  1. the directory named by the environment variable DOMUS_LIB_DIR;
  2. the directory lib/ARCH of the pack (ARCH as the Prolog flag `arch`;
     the pack is the directory above the one holding this file), where a
     pack installation puts it;
  3. the directory build/lib of the source tree (a CMake build).

If none holds it, loading this module raises
existence_error(foreign_library, domus_pl) with a message saying how to
build it:

```
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build --target domus_pl
```
*/

                 /*******************************
                 *       FOREIGN LIBRARY        *
                 *******************************/

:- dynamic domus_root_dir/1.

:- prolog_load_context(directory, Dir),
   file_directory_name(Dir, Root),
   retractall(domus_root_dir(_)),
   assertz(domus_root_dir(Root)).

domus_library_file(File) :-
    current_prolog_flag(shared_object_extension, Ext),
    file_name_extension(domus_pl, Ext, File).

% domus_library_dir(-Dir, -Where) is nondet: candidate directories, in order.
domus_library_dir(Dir, env) :-
    getenv('DOMUS_LIB_DIR', Dir),
    Dir \== ''.
domus_library_dir(Dir, pack) :-
    domus_root_dir(Root),
    current_prolog_flag(arch, Arch),
    atomic_list_concat([Root, lib, Arch], /, Dir).
domus_library_dir(Dir, build) :-
    domus_root_dir(Root),
    atomic_list_concat([Root, build, lib], /, Dir).

domus_find_library(Path) :-
    domus_library_file(File),
    domus_library_dir(Dir, Where),
    directory_file_path(Dir, File, Path),
    (   exists_file(Path)
    ->  true
    ;   Where == env
    ->  print_message(warning, domus(no_library_in_env_dir(Dir))),
        fail
    ;   fail
    ),
    !.

domus_load_foreign :-
    (   domus_find_library(Path)
    ->  load_foreign_library(Path)
    ;   domus_library_file(File),
        domus_root_dir(Root),
        current_prolog_flag(arch, Arch),
        format(string(Msg),
               "cannot find the foreign library ~w; looked in $DOMUS_LIB_DIR, \c
                ~w/lib/~w/ and ~w/build/lib/. Build it with \c
                `cmake -S ~w -B ~w/build -DCMAKE_BUILD_TYPE=Release && \c
                cmake --build ~w/build --target domus_pl`, \c
                or set DOMUS_LIB_DIR to the directory that holds ~w",
               [File, Root, Arch, Root, Root, Root, Root, File]),
        throw(error(existence_error(foreign_library, domus_pl),
                    context(domus_load_foreign/0, Msg)))
    ).

:- multifile prolog:message//1.
prolog:message(domus(no_library_in_env_dir(Dir))) -->
    [ 'domus: DOMUS_LIB_DIR is ~w but it holds no domus_pl library; searching on'-[Dir] ].

:- initialization(domus_load_foreign, now).

:- multifile error:has_type/2.
error:has_type(domus_cloud, X) :-
    domus:'$domus_is_cloud'(X).

                 /*******************************
                 *            CLOUDS            *
                 *******************************/

%!  domus_load_cloud(+Path, -Cloud) is det.
%!  domus_load_cloud(+Path, -Cloud, +Options) is det.
%
%   Reads a point cloud or a depth image into Cloud, a `domus_cloud` blob.
%   Path is an atom or a string naming a file; its extension selects the
%   reader:
%
%     - Files ending in .pcd: a PCL point cloud (ascii, binary or binary_compressed;
%       organized or not; fields x y z, optionally rgb/rgba and label).
%     - .ply: a PLY point cloud.
%     - .png: a 16-bit single-channel depth image, back-projected with a
%       pinhole model into an organized cloud in the camera optical frame
%       (x right, y down, z forward; metres).  Pixels with depth 0 or beyond
%       max_depth become invalid (NaN) points.
%
%   Options (only used for .png files, but checked for every file; the
%   first occurrence of an option counts; written Name(Value) or
%   Name = Value):
%
%     - fx(+F), fy(+F): focal lengths [pixels], 1 to 1e6.  Default 525.
%     - cx(+F), cy(+F): principal point [pixels], within 1e6.  Default 319.5
%       and 239.5.  The defaults are a 640 x 480 Kinect's: a principal point
%       more than a quarter of the image's width (height) from its centre is
%       domain_error(cx, Path) (cy): intrinsics of another image size.
%     - depth_encoding(+Enc): how the 16-bit values map to metres: `tum`
%       (value/5000, TUM RGB-D), `mm` (value/1000, Kinect v2, Redwood,
%       ICL-NUIM), `sun` (SUN RGB-D: rotate right by 3 bits, then /1000) or
%       `scale` (value * depth_scale).  Default `mm`.
%     - depth_scale(+M): metres per unit for depth_encoding(scale), > 0;
%       required with it (domain_error(domus_load_option, _) without).
%       A scale so small that no depth is left (1e-320) gives
%       domain_error(non_empty_cloud, Path).
%     - max_depth(+M): farther readings are invalid [m], > 0.  Default 10.
%
%   Numbers may be integers or floats.  See [Errors](#domus-errors) for the
%   errors; in particular existence_error(file, Path),
%   domain_error(cloud_file, Path) for a corrupt file and
%   domain_error(non_empty_cloud, Path) for a file without any valid point.

domus_load_cloud(Path, Cloud) :-
    load_cloud(Path, Cloud, [], domus_load_cloud/2).

domus_load_cloud(Path, Cloud, Options) :-
    load_cloud(Path, Cloud, Options, domus_load_cloud/3).

load_cloud(Path, Cloud, Options, PI) :-
    check_path(Path, PI),
    check_options(Options, load, PI, Pairs),
    '$domus_load_cloud'(Path, Pairs, PI, Cloud).

check_path(Path, PI) :-
    (   var(Path)
    ->  throw(error(instantiation_error, context(PI, "the path is unbound")))
    ;   atom(Path)
    ->  true
    ;   string(Path)
    ->  true
    ;   throw(error(type_error(text, Path),
                    context(PI, "a path is an atom or a string")))
    ).

%!  domus_is_cloud(@Term) is semidet.
%
%   True when Term is a cloud blob made by domus_load_cloud/2,3.  The type
%   `domus_cloud` is also known to must_be/2 and is_of_type/2.

domus_is_cloud(Term) :-
    '$domus_is_cloud'(Term).

%!  domus_cloud_property(+Cloud, ?Property) is nondet.
%
%   Properties of a cloud.  Property is one of:
%
%     - points(-N): number of points, including invalid ones of an
%       organized cloud (width*height).
%     - valid_points(-N): points with finite coordinates, not at the origin.
%     - organized(-Bool): `true` when the cloud keeps its image grid
%       (height > 1).
%     - width(-W), height(-H): columns and rows; an unorganized cloud has
%       width N and height 1.
%     - has_rgb(-Bool): whether the points have a colour.
%     - has_label(-Bool): whether the points have a label.
%     - source(-Path): the file it was read from (an atom).
%
%   @error type_error(domus_cloud, Cloud) if Cloud is not a cloud.
%   @error domain_error(domus_cloud_property, Property) for an unknown
%   property.

domus_cloud_property(Cloud, Property) :-
    check_cloud(Cloud, domus_cloud_property/2),
    '$domus_cloud_info'(Cloud, domus_cloud_property/2, Props),
    (   var(Property)
    ->  member(Property, Props)
    ;   cloud_property_name(Property)
    ->  memberchk(Property, Props)
    ;   throw(error(domain_error(domus_cloud_property, Property),
                    context(domus_cloud_property/2, "unknown cloud property")))
    ).

cloud_property_name(points(_)).
cloud_property_name(valid_points(_)).
cloud_property_name(organized(_)).
cloud_property_name(width(_)).
cloud_property_name(height(_)).
cloud_property_name(has_rgb(_)).
cloud_property_name(has_label(_)).
cloud_property_name(source(_)).

check_cloud(Cloud, PI) :-
    (   var(Cloud)
    ->  throw(error(instantiation_error, context(PI, "the cloud is unbound")))
    ;   '$domus_is_cloud'(Cloud)
    ->  true
    ;   throw(error(type_error(domus_cloud, Cloud),
                    context(PI, "expected a cloud from domus_load_cloud/2,3")))
    ).

%!  domus_live_clouds(-Count) is det.
%
%   Count is the number of clouds whose memory is still held: loaded and
%   not yet reclaimed by atom garbage collection (see
%   garbage_collect_atoms/0).  For tests and leak hunting.

domus_live_clouds(Count) :-
    '$domus_live_clouds'(Count).

                 /*******************************
                 *          EXTRACTION          *
                 *******************************/

%!  domus_extract(+Cloud, -Components, +Options) is det.
%
%   Levels Cloud into the base frame and extracts its components, as
%   domus_scene/3 does, keeping only the list of components.  Each
%   component is a term
%
%   ```
%   component(Id, Type, Properties)
%   ```
%
%   where Id is an atom made of the type's letter and an index within the
%   type (`h0`, `v3`, `l1`), Type is `horizontal`, `vertical` or `leg`, and
%   Properties is this list, in this order (base frame; metres, square
%   metres, floats unless said otherwise):
%
%     - points(N): number of points of the component (integer).
%     - height(H): mean z of the points.
%     - height_dev(D): standard deviation of z.
%     - area(A): occupied area on the component's own plane [m^2].
%     - center(point(X,Y,Z)): mean of the points.
%     - z_min(Z0), z_max(Z1): z extent.
%     - pca_values([V1,V2,V3]): eigenvalues of the covariance, descending
%       [m^2].
%     - pca_vectors([[X1,Y1,Z1],[X2,Y2,Z2],[X3,Y3,Z3]]): the unit
%       eigenvectors, in the order of the values.
%     - footprint([X-Y, ...]): the convex polygon of the floor projection,
%       counter-clockwise.
%     - normal_xy(X-Y): vertical planes and legs only: the horizontal unit
%       normal of the component's own plane.
%     - top_cut(Bool): vertical planes and legs only: `true` when its top
%       edge lies on the image's first or last valid row (organized clouds),
%       so that z_max is where the view ends, not the surface's edge.
%     - top_hidden(Bool): vertical planes and legs only: `true` when its top
%       is cut (top_cut) or, for a vertical plane of an organized cloud,
%       when right above its top edge the image shows a nearer surface along
%       at least half of it (a far wall seen under a table's top), so that
%       z_max is where something in front hides it.
%     - indices([I, ...]): only with option indices(true): the 0-based
%       indices of the component's points in Cloud (integers).
%
%   Components come horizontals first, then verticals, then legs.  Use
%   domus_component_property/2 to read them.
%
%   Options (written Name(Value) or Name = Value; the first occurrence
%   counts; numbers may be integers or floats unless an integer is asked
%   for).  Apart from frame/1, transform/1, camera_height/1, pitch/1 and
%   indices/1 they are the parameters of the C++ core (LevellingParams and
%   ExtractionParams, the C++ name being the option name with its unit
%   suffix, e.g. floor_cut_m); their types come from the core's table and
%   their ranges are checked by the core.
%
%   *How the cloud is levelled* (sensor frame to base frame).  Without any
%   of these the transform is estimated from the data (the floor is found):
%
%     - frame(+Frame): what the input frame is: `auto` (default: try an
%       optical-frame and a z-up hypothesis, keep the better), `optical`
%       (camera optical frame, x right, y down, z forward; up and floor are
%       estimated), `zup` (gravity-aligned z up, only the floor height is
%       estimated) or `base` (already the base frame: identity).
%     - transform(+List): the sensor -> base transform as 16 numbers,
%       row-major (p_base = T * p_sensor).  It must be a rigid motion.
%     - camera_height(+M): the camera (optical frame) is M metres above the
%       floor [m], in (0, 10].  Not together with transform/1.
%     - pitch(+Deg): with camera_height/1: the camera looks down by Deg
%       degrees (0 = horizontally) [deg], in [-90, 90].  Default 0.
%
%   *Floor estimation* (used only when the transform is estimated, which
%   is also when their ranges are checked):
%
%     - max_samples(+N): at most N points, evenly spread, are used to
%       estimate the floor [points]; integer in [100, 1000000].  Default
%       20000.
%     - prior_cone(+Deg): the up direction lies within this angle of the
%       frame's prior [deg], in (0, 90).  Default 50.
%     - min_floor_fraction(+F): the floor holds at least this share of the
%       samples, in (0, 1).  Default 0.02.
%     - floor_inlier(+M): plane inlier distance of the floor search and fit
%       [m], in (0, 1).  Default 0.03.
%     - min_floor_contrast(+F): the floor holds at least F times the points
%       of the slab of the same thickness just above it, >= 1.  Default 1.5.
%     - min_camera_height(+M), max_camera_height(+M): for optical frames,
%       the plausible heights of the sensor above the floor [m], 0 =< min <
%       max.  Defaults 0.15 and 3.0.
%
%   *Horizontal planes* (height histogram):
%
%     - floor_cut(+M): points below this height are floor and dropped [m],
%       in [0, 2).  Default 0.10.
%     - max_height(+M): points above are ignored [m], above floor_cut and
%       at most 10.  Default 2.60.
%     - max_range(+M): points farther than this in x or y are ignored [m],
%       in (0, 100]: a Kinect-class sensor's rated range (and the
%       knowledge base's view_max_range); raise it for a longer-range
%       sensor.  Default 4.5.
%     - height_bin(+M): height-histogram bin [m], in [0.001, 0.2].  Default
%       0.01.
%     - thin_cell(+M): the height histogram counts the points of floor
%       cells whose z extent is at most this, so that walls do not raise its
%       baseline [m], > 0.  Default 0.08.
%     - dp_epsilon_frac(+F): Douglas-Peucker tolerance as a fraction of the
%       highest bin, in [0, 1).  Default 0.02.
%     - peak_min_prominence_frac(+F): a peak rises at least this share of
%       the highest bin, in (0, 1).  Default 0.04.
%     - peak_half_width(+M): a band extends at most this far from its
%       peak's summit [m], in (0, 0.5].  Default 0.03.
%     - vertical_window(+M): window above/below a band used to tell a
%       horizontal cell from a vertical one [m], in [0, 1].  Default 0.10.
%     - horizontal_dominance(+F): a cell is horizontal when its band points
%       outnumber F times the points in the window, >= 0.  Default 1.
%     - residual_max_bands(+N): once the planes of the bands found are
%       taken, the histogram of the points left is searched once more and at
%       most N new bands (the most prominent) are taken: a small far surface
%       makes no peak beside a large near one [bands], integer in [0, 16]
%       (0: one search).  Default 4.
%     - on_top_max_rise(+M): a plane of that second search, smaller than a
%       plane already taken, centred over it and at most M higher, lies on it
%       (pillows on a mattress) and is dropped [m], >= 0.  Default 0.25.
%     - steep_min_share(+F): a band's cluster at least F of whose cells,
%       with their neighbours along the line of sight, hold more of the
%       window's points than band points is a steep or vertical surface (a
%       far wall seen through the sensor's depth steps) and is dropped
%       [share of cells], in [0, 1] (0: off).  Default 0.9.
%
%   *Clustering on the floor projection*:
%
%     - cell(+M): floor-grid and own-plane occupancy cell [m], in
%       [0.005, 0.5].  Default 0.02.
%     - cluster_gap_cells(+N): gap bridged when clustering [cells], integer
%       in [1, 10].  Default 3.
%     - closing_cells(+N): radius of the closing before the area is counted
%       [cells], integer in [0, 10].  Default 2.
%     - min_horizontal_points(+N): smaller horizontal clusters are dropped,
%       integer >= 0.  Default 300.
%     - min_horizontal_area(+A): smaller horizontal clusters are dropped
%       [m^2], >= 0.  Default 0.02.
%
%   *Vertical planes and legs*:
%
%     - min_vertical_span(+M): a cell is vertical if its z extent reaches
%       this [m], > 0.  Default 0.12.
%     - min_cell_points(+N): ... and it holds at least N points, integer
%       >= 1.  Default 3.
%     - leg_max_width(+M): a blob at most this wide is a leg candidate
%       [m], > 0.  Default 0.12.
%     - leg_max_radius(+M): square root of a leg's 2nd PCA eigenvalue at
%       most this [m], > 0.  Default 0.035.
%     - leg_min_vertical_cos(+F): |first PCA axis . z| of a leg at least
%       this, in [0, 1].  Default 0.90.
%     - leg_min_length(+M): a leg is at least this tall [m], >= 0.  Default
%       0.10.
%     - leg_merge_gap(+M): legs side by side (footprints this close [m], z
%       extents overlapping by 80 %) whose union is a vertical plane become
%       that plane, and so does a leg this close to a vertical plane that
%       spans the same heights (80 % of the longer, neither end more than
%       5 cm beyond the plane's), in [0, 1]; 0 = off.
%       Default 0.02.
%     - leg_max_bottom(+M): a leg reaches down to at most this height [m],
%       >= 0.  Default 0.35.
%     - corner_split(+M): a line whose blob bends this far from its chord is
%       split [m], > 0.  Default 0.08.
%     - vertical_gap(+M): gap on the own plane that separates two pieces
%       [m], at least cell.  Default 0.06.
%     - max_plane_thickness(+M): square root of the smallest PCA eigenvalue
%       of a vertical plane at most this [m], > 0.  Default 0.06.
%     - min_vertical_points(+N), min_leg_points(+N): smaller vertical
%       planes / legs are dropped, integers >= 0.  Defaults 300 and 80.
%     - min_vertical_area(+A): smaller vertical planes are dropped [m^2],
%       >= 0.  Default 0.03.
%
%   *Sparse clouds*: the point-count thresholds are meant for a full
%   640x480 frame.  An unorganized cloud with fewer valid points than
%   reference_points has them scaled by s = valid / reference_points, and
%   cell divided by sqrt(s) (at most max_adapted_cell).  Organized clouds
%   are never adapted.
%
%     - adapt_density(+Bool): adapt sparse unorganized clouds.  Default
%       `true`.
%     - reference_points(+N): valid points of a full frame [points], >= 1
%       (a number).  Default 300000.
%     - max_adapted_cell(+M): the largest adapted cell [m], in
%       [0.005, 0.5].  Default 0.06.
%
%   *Organized clouds*:
%
%     - pixel_stride(+N): read every N-th pixel of every N-th row [pixels],
%       integer in [1, 8]; the point-count thresholds are divided by N^2
%       and min_cell_points by N.  Components hold the sampled points.
%       Faster, but small legs are lost first; 1 reads every pixel.
%       Default 1.
%     - checkerboard(+Bool): of the pixels read, only every other one of
%       each row, offset by one from row to row: half of them, every row
%       kept.  The point-count thresholds are halved and min_cell_points
%       divided by sqrt(2).  About 1.6 times faster; far small parts are
%       lost first; `false` reads every pixel.  Default `true`.
%
%   *Output*:
%
%     - indices(+Bool): add indices(List) to every component.  Default
%       `false`.
%
%   domus_default_options/2 gives the defaults.  The core checks the
%   ranges of its parameters, also those that involve two options
%   (max_height above floor_cut, vertical_gap at least cell,
%   min_camera_height below max_camera_height), raising
%   domain_error(Name, Value).  tests/prolog/test_bindings.plt checks that
%   this list names exactly the options of the core's table, with their
%   units and defaults.
%
%   @error domain_error(floor, Cloud) when the cloud cannot be levelled (no
%   floor found): give transform/1, camera_height/1 or frame/1.
%   @see [Errors](#domus-errors) for all errors.

domus_extract(Cloud, Components, Options) :-
    scene(Cloud, Options, domus_extract/3, scene(_, _, Components, _)).

%!  domus_scene(+Cloud, -Scene, +Options) is det.
%
%   Like domus_extract/3 but with how the cloud was levelled and the time
%   spent.  Scene is
%
%   ```
%   scene(Transform, Method, Components, Timing)
%   ```
%
%     - Transform: the sensor -> base transform used, 16 floats, row-major.
%     - Method: how it was obtained: `given` (transform/1), `height_pitch`
%       (camera_height/1), `identity` (frame(base)), `estimated_optical` or
%       `estimated_zup` (estimated from the floor).
%     - Components: as for domus_extract/3.
%     - Timing: a list Stage-Milliseconds (floats): `levelling` first, then
%       the extraction stages of the core in order, then `total`.
%
%   Options are those of domus_extract/3.

domus_scene(Cloud, Scene, Options) :-
    scene(Cloud, Options, domus_scene/3, Scene).

scene(Cloud, Options, PI, Scene) :-
    check_cloud(Cloud, PI),
    check_options(Options, extract, PI, Pairs),
    '$domus_process'(Cloud, Pairs, PI, Scene0),
    Scene = Scene0.

%!  domus_component_property(+Component, ?Property) is nondet.
%
%   Reads a component of domus_extract/3.  Property is id(Id), type(Type)
%   or one of the component's properties (points(N), height(H),
%   height_dev(D), area(A), center(point(X,Y,Z)), z_min(Z0), z_max(Z1),
%   pca_values(L), pca_vectors(L), footprint(L), normal_xy(X-Y),
%   top_cut(Bool), top_hidden(Bool), indices(L)).  With Property unbound it
%   enumerates them all.  It fails for a known property the component does
%   not have (normal_xy, top_cut or top_hidden of a horizontal plane,
%   indices without indices(true)).
%
%   @error type_error(domus_component, Component) if Component is not a
%   component(Id, Type, Properties) term.
%   @error domain_error(domus_component_property, Property) for an unknown
%   property.

domus_component_property(Component, Property) :-
    (   var(Component)
    ->  throw(error(instantiation_error,
                    context(domus_component_property/2, "the component is unbound")))
    ;   Component = component(Id, Type, Props),
        atom(Id), atom(Type), is_list(Props)
    ->  (   var(Property)
        ->  (   Property = id(Id)
            ;   Property = type(Type)
            ;   member(Property, Props)
            )
        ;   Property = id(X)
        ->  X = Id
        ;   Property = type(X)
        ->  X = Type
        ;   component_property_name(Property)
        ->  memberchk(Property, Props)
        ;   throw(error(domain_error(domus_component_property, Property),
                        context(domus_component_property/2, "unknown component property")))
        )
    ;   throw(error(type_error(domus_component, Component),
                    context(domus_component_property/2,
                            "expected component(Id, Type, Properties)")))
    ).

component_property_name(points(_)).
component_property_name(height(_)).
component_property_name(height_dev(_)).
component_property_name(area(_)).
component_property_name(center(_)).
component_property_name(z_min(_)).
component_property_name(z_max(_)).
component_property_name(pca_values(_)).
component_property_name(pca_vectors(_)).
component_property_name(footprint(_)).
component_property_name(normal_xy(_)).
component_property_name(top_cut(_)).
component_property_name(top_hidden(_)).
component_property_name(indices(_)).

%!  domus_default_options(?Kind, -Options) is nondet.
%
%   Options are the defaults of the C++ core as a list of Name(Value), for
%   Kind `load` (the options of domus_load_cloud/3) or `extract` (those of
%   domus_extract/3 and domus_scene/3, without transform/1,
%   camera_height/1 and pitch/1 which have no default).
%
%   @error domain_error(oneof([extract, load]), Kind) for another Kind.

domus_default_options(Kind, Options) :-
    '$domus_defaults'(Extract, Load),
    (   Kind == extract
    ->  Options = Extract
    ;   Kind == load
    ->  Options = Load
    ;   var(Kind)
    ->  (   Kind = extract, Options = Extract
        ;   Kind = load, Options = Load
        )
    ;   throw(error(domain_error(oneof([extract, load]), Kind),
                    context(domus_default_options/2, "the kind is extract or load")))
    ).

                 /*******************************
                 *           OPTIONS            *
                 *******************************/

% option_spec(?Kind, ?Name, -Type, -Range, -Unit)
%   Type:  float | integer | bool | oneof(Atoms) | transform
%   Range: any | ge(L) | gt(L) | le(H) | [lo, hi] as range(LoKind, Lo, Hi, HiKind)
%          with LoKind/HiKind in {incl, excl}
%   Unit:  text for the message
%
%   The options that are parameters of the core (levelling and extraction) come from the
%   core's own table, core_param/4; their ranges are checked by the core, which raises
%   domain_error(Name, Value).  Written here are only the options that are not core
%   parameters.

% The depth image's numbers: their ranges are the core's (domus::validate(DepthImageParams),
% checked for every file).
option_spec(load, fx,             float, any, "pixels").
option_spec(load, fy,             float, any, "pixels").
option_spec(load, cx,             float, any, "pixels").
option_spec(load, cy,             float, any, "pixels").
option_spec(load, depth_encoding, oneof([tum, mm, millimetres, millimeters, sun, scale]), any, "").
option_spec(load, depth_scale,    float, any, "m per unit").
option_spec(load, max_depth,      float, any, "m").

option_spec(extract, frame,              oneof([auto, optical, zup, base]), any, "").
option_spec(extract, transform,          transform, any, "").
option_spec(extract, camera_height,      float, range(excl, 0, 10, incl), "m").
option_spec(extract, pitch,              float, range(incl, -90, 90, incl), "deg").
option_spec(extract, Name, Type, any, Unit) :-
    core_param(Name, Kind, Unit, _),
    param_kind_type(Kind, Type).
option_spec(extract, indices,            bool, any, "").

param_kind_type(real, float).
param_kind_type(int,  integer).
param_kind_type(size, integer).
param_kind_type(bool, bool).

% core_param(?Name, ?Kind, ?Unit, ?Default): the core's parameter table as exported by the
% foreign library ('$domus_params'/1), loaded once.
:- dynamic core_param/4.

domus_load_params :-
    '$domus_params'(Params),
    retractall(core_param(_, _, _, _)),
    forall(member(param(Name, Kind, Unit, Default), Params),
           assertz(core_param(Name, Kind, Unit, Default))).

:- initialization(domus_load_params, now).

option_domain(load, domus_load_option).
option_domain(extract, domus_extract_option).

% check_options(+Options, +Kind, +PI, -Pairs): Pairs is a list Name-Value
% with the first occurrence of each option, values checked and numbers as
% given (the foreign code converts integers to floats).
check_options(Options, Kind, PI, Pairs) :-
    '$skip_list'(_, Options, Tail),
    (   Tail == []
    ->  true
    ;   var(Tail)
    ->  throw(error(instantiation_error, context(PI, "the options are a partial list")))
    ;   throw(error(type_error(list, Options), context(PI, "options are a list")))
    ),
    check_option_list(Options, Kind, PI, [], Pairs).

check_option_list([], _, _, _, []).
check_option_list([Opt|Opts], Kind, PI, Seen, Pairs) :-
    option_name_value(Opt, Kind, PI, Name, Value),
    (   memberchk(Name, Seen)
    ->  Pairs = Pairs1
    ;   once(option_spec(Kind, Name, Type, Range, Unit)),
        check_value(Type, Range, Unit, Name, Value, PI),
        Pairs = [Name-Value|Pairs1]
    ),
    check_option_list(Opts, Kind, PI, [Name|Seen], Pairs1).

option_name_value(Opt, Kind, PI, Name, Value) :-
    (   var(Opt)
    ->  throw(error(instantiation_error, context(PI, "an option is unbound")))
    ;   Opt = (N = V), atom(N)
    ->  Name = N, Value = V
    ;   compound(Opt), compound_name_arity(Opt, N, 1)
    ->  arg(1, Opt, V),
        Name = N, Value = V
    ;   Name = '$none'
    ),
    (   option_spec(Kind, Name, _, _, _)
    ->  true
    ;   option_domain(Kind, Domain),
        known_options_message(Kind, Opt, Msg),
        throw(error(domain_error(Domain, Opt), context(PI, Msg)))
    ).

known_options_message(Kind, Opt, Msg) :-
    findall(N, option_spec(Kind, N, _, _, _), Names),
    atomic_list_concat(Names, ', ', Known),
    format(string(Msg), "unknown option ~q (known: ~w)", [Opt, Known]).

check_value(_, _, _, Name, Value, PI) :-
    var(Value),
    !,
    format(string(Msg), "the value of option ~w is unbound", [Name]),
    throw(error(instantiation_error, context(PI, Msg))).
check_value(float, Range, Unit, Name, Value, PI) :-
    !,
    (   number(Value)
    ->  true
    ;   (   Unit == ""
        ->  format(string(Msg), "option ~w needs a number", [Name])
        ;   format(string(Msg), "option ~w needs a number [~w]", [Name, Unit])
        ),
        throw(error(type_error(float, Value), context(PI, Msg)))
    ),
    (   float(Value), \+ finite_float(Value)
    ->  format(string(Msg), "option ~w needs a finite number", [Name]),
        throw(error(domain_error(Name, Value), context(PI, Msg)))
    ;   true
    ),
    check_range(Range, Unit, Name, Value, PI).
check_value(integer, Range, Unit, Name, Value, PI) :-
    !,
    (   integer(Value)
    ->  true
    ;   format(string(Msg), "option ~w needs an integer", [Name]),
        throw(error(type_error(integer, Value), context(PI, Msg)))
    ),
    check_range(Range, Unit, Name, Value, PI).
check_value(bool, _, _, Name, Value, PI) :-
    !,
    (   ( Value == true ; Value == false )
    ->  true
    ;   format(string(Msg), "option ~w needs true or false", [Name]),
        throw(error(type_error(bool, Value), context(PI, Msg)))
    ).
check_value(oneof(Values), _, _, Name, Value, PI) :-
    !,
    (   atom(Value)
    ->  true
    ;   format(string(Msg), "option ~w needs one of ~w", [Name, Values]),
        throw(error(type_error(atom, Value), context(PI, Msg)))
    ),
    (   memberchk(Value, Values)
    ->  true
    ;   atomic_list_concat(Values, ', ', Known),
        format(string(Msg), "option ~w needs one of ~w, not ~q", [Name, Known, Value]),
        throw(error(domain_error(Name, Value), context(PI, Msg)))
    ).
check_value(transform, _, _, Name, Value, PI) :-
    !,
    (   is_list(Value)
    ->  true
    ;   throw(error(type_error(list, Value),
                    context(PI, "transform(List) needs a list of 16 numbers")))
    ),
    (   member(X, Value), var(X)
    ->  instantiation_error(X)
    ;   member(X, Value), \+ number(X)
    ->  throw(error(type_error(float, X),
                    context(PI, "transform(List) needs a list of 16 numbers")))
    ;   true
    ),
    (   length(Value, 16), \+ ( member(X, Value), float(X), \+ finite_float(X) )
    ->  true
    ;   throw(error(domain_error(Name, Value),
                    context(PI, "transform(List) needs 16 finite numbers (row-major sensor -> base)")))
    ).

finite_float(X) :-
    X =:= X,                    % not NaN
    X =\= inf,
    X =\= -inf.

check_range(any, _, _, _, _) :- !.
check_range(Range, Unit, Name, Value, PI) :-
    (   in_range(Range, Value)
    ->  true
    ;   range_text(Range, Text),
        (   Unit == ""
        ->  format(string(Msg), "option ~w must be ~w, got ~w", [Name, Text, Value])
        ;   format(string(Msg), "option ~w must be ~w [~w], got ~w", [Name, Text, Unit, Value])
        ),
        throw(error(domain_error(Name, Value), context(PI, Msg)))
    ).

in_range(gt(L), V) :- V > L.
in_range(ge(L), V) :- V >= L.
in_range(range(LK, L, H, HK), V) :-
    (   LK == incl -> V >= L ; V > L ),
    (   HK == incl -> V =< H ; V < H ).

range_text(gt(L), T) :- format(string(T), "> ~w", [L]).
range_text(ge(L), T) :- format(string(T), ">= ~w", [L]).
range_text(range(LK, L, H, HK), T) :-
    ( LK == incl -> LB = '[' ; LB = '(' ),
    ( HK == incl -> HB = ']' ; HB = ')' ),
    format(string(T), "in ~w~w, ~w~w", [LB, L, H, HB]).

                 /*******************************
                 *  FREE SPACE ABOVE SURFACES   *
                 *******************************/

% Added for the knowledge base (prolog/domus_map.pl, prolog/domus_queries.pl); the C++ is
% foreign/src/core/occupancy.cpp.

%!  domus_surface_occupancy(+Cloud, +Transform, +Plane, -Grid, +Options) is det.
%
%   Grid is the occupancy grid of the points of Cloud that stand above a
%   horizontal surface.  Transform (16 numbers, row-major) maps Cloud's
%   points into the frame of Plane (e.g. base <- sensor, the transform of
%   domus_scene/3, or map <- sensor).  Plane is
%   `plane(point(X,Y,Z), normal(NX,NY,NZ), Polygon)`: a point of the plane,
%   its upward normal and its footprint, a list of X-Y [m].  Grid is
%
%   ```
%   occupancy_grid(X0, Y0, Cell, Cols, Rows, RowStrings, ClutterFrom)
%   ```
%
%   X0, Y0 the lower-left corner of the first cell [m], Cell the cell size
%   [m], RowStrings a list of Rows strings of Cols characters, row 0 the
%   lowest y: `' '` outside the polygon, `'?'` inside but not seen (no
%   point: occluded or too sparse), `'.'` surface seen and free, `'#'`
%   clutter (points between ClutterFrom and max_above above the plane).
%   Options:
%
%     - cell(+M): grid cell [m], in [0.005, 0.2].  Default 0.02.
%     - min_above(+M), max_above(+M): clutter heights above the plane [m].
%       Defaults 0.01 and 0.30.
%     - plane_dev(+M), noise_factor(+F): the lower bound is raised to
%       F * M when that is higher (a noisy plane's own points are not
%       clutter).  Defaults 0 and 2.5.
%     - min_clutter_points(+N): points a clutter cell needs.  Default 2.
%     - closing_cells(+N): holes of the seen surface up to 2N cells are
%       closed [cells], in [0, 5].  Default 1.
%
%   @error domain_error(Name, Value) for a bad option or plane.
%   @error domain_error(domus_occupancy_option, O) for an option that is
%   not Name(Value) or not one of these.
%   @error domain_error(transform, T) unless Transform is a rigid motion
%   (a rotation within 1e-3, last row 0 0 0 1).

domus_surface_occupancy(Cloud, Transform, Plane, Grid, Options) :-
    PI = domus_surface_occupancy/5,
    check_cloud(Cloud, PI),
    must_be(list, Transform),
    must_be(list, Options),
    Names = [cell, min_above, max_above, plane_dev, noise_factor, min_clutter_points,
             closing_cells],
    forall(member(O, Options),
           (   var(O) -> instantiation_error(O)
           ;   compound(O), compound_name_arity(O, N, 1), memberchk(N, Names)
           ->  true
           ;   atomic_list_concat(Names, ', ', Known),
               format(string(Msg), "an option is Name(Value), Name one of ~w", [Known]),
               throw(error(domain_error(domus_occupancy_option, O), context(PI, Msg)))
           )),
    findall(N-V, ( member(O, Options), O =.. [N, V] ), Pairs),
    '$domus_occupancy'(Cloud, Transform, Plane, Pairs, PI, Grid).

%!  domus_free_spot(+Grid, +RadiusM, -Spot, +Options) is semidet.
%
%   Spot is the free spot of Grid (domus_surface_occupancy/5) deepest in
%   the region where a disc of RadiusM [m] fits, keeping the margins:
%   `spot(point(X,Y), ClutterClearance, EdgeClearance, FreeArea, Cells)`,
%   the clearances from the centre to the nearest clutter/unseen cell and
%   to the polygon's edge [m], FreeArea [m^2] the area of all Cells where
%   the disc's centre fits.  Fails when the disc fits nowhere.  Options:
%   clutter_margin(+M) (default 0.03), edge_margin(+M) (default 0.05),
%   prefer(+point(X,Y)): among equally deep spots the nearest to it.

domus_free_spot(Grid, Radius, Spot, Options) :-
    must_be(list, Options),
    forall(member(O, Options),
           (   var(O) -> instantiation_error(O)
           ;   memberchk(O, [clutter_margin(_), edge_margin(_), prefer(_)])
           ->  (   arg(1, O, V), var(V) -> instantiation_error(V) ; true )
           ;   throw(error(domain_error(domus_free_spot_option, O),
                           context(domus_free_spot/4, "known: clutter_margin, edge_margin, prefer")))
           )),
    option_value(clutter_margin, Options, 0.03, CM),
    option_value(edge_margin, Options, 0.05, EM),
    option_value(prefer, Options, none, Prefer),
    '$domus_free_spot'(Grid, Radius, CM, EM, Prefer, domus_free_spot/4, Spot).

option_value(Name, Options, Default, Value) :-
    Opt =.. [Name, V],
    (   memberchk(Opt, Options) -> Value = V ; Value = Default ).

%!  domus_clutter_blobs(+Grid, -Blobs) is det.
%
%   Blobs are the 8-connected groups of clutter cells of Grid, largest
%   first: `blob(point(X,Y), AreaM2, Cells, box(MinX, MinY, MaxX, MaxY))`
%   [m, m^2].

domus_clutter_blobs(Grid, Blobs) :-
    '$domus_clutter_blobs'(Grid, domus_clutter_blobs/2, Blobs).

% query_term(+Text, -Goal, -Bindings): the one term of a query text (a final full stop
% allowed), for domus_serve's /ask and the C++ KnowledgeBase::ask: text after it
% ("place_for(glass, S, P). halt") is a syntax error, not dropped.
query_term(Text, Goal, Bindings) :-
    term_string(Goal, Text, [variable_names(Bindings)]),
    (   Goal \== end_of_file, more_terms(Text)
    ->  throw(error(syntax_error(one_query_only), context(_, "the query holds more than one term")))
    ;   true
    ).

% more_terms(+Text): a second term follows the first (read with a full stop added at the end,
% as term_string/3 does not need one).
more_terms(Text) :-
    split_string(Text, "", " \t\r\n", [T0]),
    (   sub_string(T0, _, 1, 0, ".") -> T = T0 ; string_concat(T0, " .", T) ),
    setup_call_cleanup(open_string(T, In),
                       catch(( read_term(In, _, []), read_term(In, Second, []) ), _, fail),
                       close(In)),
    Second \== end_of_file.
