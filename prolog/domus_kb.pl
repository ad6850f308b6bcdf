:- module(domus_kb,
          [ kb_load_ontology/1,         % +File
            kb_ontology_loaded/1,       % -Files
            kb_class_iri/2,             % ?Class, ?IRI
            kb_furniture_class/1,       % ?Class
            kb_known_class/1,           % +Class
            kb_is_a/2,                  % ?Class, ?Super
            kb_class_affords/2,         % ?Class, ?Affordance
            kb_class_affords/3,         % ?Class, ?Affordance, -Via
            kb_main_role/2,             % ?Class, ?Role
            kb_soft_role/1,             % ?Role
            kb_affordance/1,            % ?Affordance
            kb_component_class/2,       % ?Type, ?Class
            kb_external_class/2,        % ?Class, ?ExternalIRI
            object_footprint/2,         % ?Object, ?Shape
            object_radius/2,            % +Object, -RadiusM
            kb_setting/2,               % ?Name, ?Value
            kb_set_setting/2,           % +Name, +Value
            kb_check_setting/2,         % +Name, +Value
            kb_check_setting/3,         % +Name, +Value, +Context
            kb_reset_settings/0
          ]).
:- use_module(library(semweb/rdf11)).
:- use_module(library(semweb/turtle)).
:- use_module(library(sgml)).
:- use_module(library(rdf), [load_rdf/2]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).

/** <module> Domus knowledge base: the ontology and the robot's settings

The ontology (ontology/domus.ttl, OWL in Turtle) is loaded into the semweb
RDF store when this module is loaded.  Class local names are the model names
used by recognition (`dining_table`, `chair`, `couch`, `centre_table`, `bed`,
`chest_of_drawers`, `unknown`), so the recognised class atom `C` is the OWL
class `domus:C`.

Every rule of the knowledge base that depends on what a class *is* asks this
graph through the predicates below; no rule lists furniture classes.  A new
class in a Turtle file loaded with kb_load_ontology/1, e.g.

```
domus:bench a owl:Class ; rdfs:subClassOf domus:seating ;
    rdfs:subClassOf [ a owl:Restriction ; owl:onProperty domus:mainPart ;
                      owl:someValuesFrom domus:seat_part ] .
```

makes benches answer can_sit/3 with no rule changed.

```
?- kb_is_a(centre_table, table).
true.
?- findall(C, kb_class_affords(C, sitting), Cs).
Cs = [chair, couch, bed].
```

Settings (kb_setting/2) are the robot's defaults used by the map and the
queries; every query also accepts them as options.
*/

:- rdf_register_prefix(domus, 'http://domus-project.org/ontology/domus#', [force(true)]).
:- rdf_register_prefix(soma, 'http://www.ease-crc.org/ont/SOMA.owl#', [force(true)]).
:- rdf_register_prefix(knowrob, 'http://knowrob.org/kb/knowrob.owl#', [force(true)]).
:- rdf_register_prefix(dul, 'http://www.ontologydesignpatterns.org/ont/dul/DUL.owl#', [force(true)]).

:- dynamic loaded_ontology/1.

% The questions of the map ask the ontology the same few things (what a class affords, its
% main part's role, whether a role is soft) for every surface.  Their answers for a bound
% class or role are kept here, with the RDF store's generation (rdf_generation/1), which
% changes with every triple added or removed: loading or reloading an ontology (even by
% rdf_load/2 directly) invalidates them all.
:- dynamic kb_memo/3.                   % Key, RdfGeneration, Solutions

% memo_solutions(+Key, +Template, :Goal, -Solutions): Solutions = findall(Template, Goal),
% from the memo when it was computed for the current generation of the RDF store.
memo_solutions(Key, Template, Goal, Sols) :-
    rdf_generation(G),
    (   kb_memo(Key, G, Sols0)
    ->  Sols = Sols0
    ;   findall(Template, Goal, Sols),
        retractall(kb_memo(Key, _, _)),
        assertz(kb_memo(Key, G, Sols))
    ).

%!  kb_load_ontology(+File) is det.
%
%   Loads an extra ontology file (Turtle, `.ttl`, or RDF/XML, `.owl`/`.rdf`)
%   into the RDF store, e.g. a file declaring a new furniture class.  The
%   project ontology ontology/domus.ttl is loaded when this module is
%   loaded.  Loading a file twice is harmless (semweb keeps one graph per
%   file).
%
%   The whole file is parsed before anything of it is loaded: a file with a
%   syntax error adds no triple (and a graph loaded from it before stays).
%
%   @error existence_error(file, File) if File does not exist.
%   @error permission_error(open, source_sink, File) if it is a directory
%   or a device.
%   @error domain_error(ontology_file, File) if its extension is none of
%   .ttl, .owl, .rdf.
%   @error syntax_error(What) if it is not valid Turtle or RDF/XML
%   (undeclared_prefix(P) for a Turtle prefix used and not declared,
%   not_rdf_xml for well-formed XML that is no RDF).

kb_load_ontology(File) :-
    must_be(text, File),
    PI = kb_load_ontology/1,
    (   exists_file(File)
    ->  true
    ;   access_file(File, exist)
    ->  throw(error(permission_error(open, source_sink, File),
                    context(PI, "the ontology file is a directory or a device, not a regular file")))
    ;   throw(error(existence_error(file, File), context(PI, "no such ontology file")))
    ),
    absolute_file_name(File, Abs),
    file_name_extension(_, Ext0, Abs),
    downcase_atom(Ext0, Ext),
    (   memberchk(Ext-Format, [ttl-turtle, owl-xml, rdf-xml])
    ->  true
    ;   throw(error(domain_error(ontology_file, File),
                    context(PI, "an ontology file is .ttl (Turtle) or .owl / .rdf (RDF/XML)")))
    ),
    check_ontology_syntax(Format, Abs),
    rdf_load(Abs, [silent(true)]),
    (   loaded_ontology(Abs) -> true ; assertz(loaded_ontology(Abs)) ).

% check_ontology_syntax(+Format, +Abs): Abs parses as Format, or a syntax_error naming it
% (semweb's loader prints the errors and loads what it can).
check_ontology_syntax(Format, Abs) :-
    catch(parse_ontology(Format, Abs), E, true),
    (   var(E)
    ->  true
    ;   parse_error(E, What, Line)
    ->  format_name(Format, Name),
        format(string(Msg), "~w, line ~w, is not valid ~w; nothing of it was loaded", [Abs, Line, Name]),
        throw(error(syntax_error(What), context(kb_load_ontology/1, Msg)))
    ;   throw(E)
    ).

% parse_error(+E, -What, -Line): E is an error of the parser about the document (its
% context a position in it), What the syntax_error's argument.  An undeclared Turtle prefix
% (existence_error(turtle_prefix, P), its context a stream handle closed by then) is the
% document's mistake too: undeclared_prefix(P).
parse_error(error(Formal, Where), What, Line) :-
    (   Formal = syntax_error(What)
    ->  true
    ;   Formal = existence_error(turtle_prefix, P)
    ->  What = undeclared_prefix(P)
    ;   Formal == not_rdf
    ->  What = not_rdf_xml
    ),
    (   Where = stream(_, Line, _, _) -> true
    ;   Where = file(_, Line, _, _) -> true
    ;   Line = '?'
    ).

format_name(turtle, "Turtle").
format_name(xml, "RDF/XML").

parse_ontology(turtle, Abs) :-
    rdf_read_turtle(Abs, _, [on_error(error)]).
parse_ontology(xml, Abs) :-
    load_structure(Abs, _, [dialect(xmlns), max_errors(0)]),
    % well-formed XML that is no RDF (<foo><bar>x</bar></foo>): semweb printed warnings and
    % loaded no triple
    (   catch(load_rdf(Abs, _), _, fail)
    ->  true
    ;   throw(error(not_rdf, file(Abs, 1, 0, 0)))
    ).

%!  kb_ontology_loaded(-Files) is det.
%
%   Files are the absolute paths of the ontology files loaded, in order.

kb_ontology_loaded(Files) :-
    findall(F, loaded_ontology(F), Files).

load_project_ontology :-
    prolog_load_context(directory, Dir),
    file_directory_name(Dir, Root),
    atomic_list_concat([Root, ontology, 'domus.ttl'], /, File),
    kb_load_ontology(File).

:- load_project_ontology.

                 /*******************************
                 *            CLASSES           *
                 *******************************/

%!  kb_class_iri(?Class, ?IRI) is semidet.
%
%   Class is the local name (an atom) of the Domus IRI IRI.
%
%   @error instantiation_error if both are unbound; type_error(atom, Class)
%   for a Class that is not an atom.

kb_class_iri(Class, IRI) :-
    class_arg(Class, kb_class_iri/2),
    (   atom(Class)
    ->  rdf_global_id(domus:Class, IRI)
    ;   atom(IRI)
    ->  rdf_global_id(domus:Class, IRI)
    ;   var(IRI)
    ->  throw(error(instantiation_error, context(kb_class_iri/2, "Class or IRI must be given")))
    ;   fail
    ).

% class_arg(@X, +PI): a class argument is unbound or an atom (a class name).
class_arg(X, PI) :-
    (   var(X) -> true
    ;   atom(X) -> true
    ;   throw(error(type_error(atom, X), context(PI, "a class is named by an atom")))
    ).

%!  kb_furniture_class(?Class) is nondet.
%
%   Class is a furniture class of the ontology (a subclass of
%   domus:furniture, furniture itself excluded).

kb_furniture_class(Class) :-
    class_arg(Class, kb_furniture_class/1),
    rdf_global_id(domus:furniture, F),
    (   atom(Class)
    ->  kb_class_iri(Class, C),
        C \== F,
        rdf_reachable(C, rdfs:subClassOf, F)
    ;   rdf_reachable(C, rdfs:subClassOf, F),
        C \== F,
        rdf_global_id(domus:Class, C)
    ).

%!  kb_known_class(+Class) is semidet.
%
%   True when Class is declared as an OWL class in the loaded ontologies.
%
%   @error instantiation_error if Class is unbound; type_error(atom, Class).

kb_known_class(Class) :-
    (   var(Class)
    ->  throw(error(instantiation_error, context(kb_known_class/1, "the class is unbound")))
    ;   class_arg(Class, kb_known_class/1)
    ),
    kb_class_iri(Class, C),
    rdf(C, rdf:type, owl:'Class'),
    !.

%!  kb_is_a(?Class, ?Super) is nondet.
%
%   Class is Super or one of its subclasses (rdfs:subClassOf, reflexive and
%   transitive, named classes only).  `kb_is_a(centre_table, table)` is
%   true; `kb_is_a(chair, table)` is false.

kb_is_a(Class, Super) :-
    class_arg(Class, kb_is_a/2),
    class_arg(Super, kb_is_a/2),
    (   atom(Class)
    ->  kb_class_iri(Class, C),
        rdf_reachable(C, rdfs:subClassOf, S),
        \+ rdf_is_bnode(S),
        rdf_global_id(domus:Super, S)
    ;   atom(Super)
    ->  kb_class_iri(Super, S),
        rdf_reachable(C, rdfs:subClassOf, S),
        \+ rdf_is_bnode(C),
        rdf_global_id(domus:Class, C)
    ;   throw(error(instantiation_error,
                    context(kb_is_a/2, "bind Class or Super (or both) to a class: kb_is_a(chair, S) or kb_is_a(C, table)")))
    ).

% restriction(+ClassIRI, +PropertyIRI, -ValueIRI): an owl:someValuesFrom restriction on
% Property (or a subproperty) on Class or one of its superclasses.
restriction(C, P, V) :-
    rdf_reachable(C, rdfs:subClassOf, S),
    rdf(S, rdfs:subClassOf, R),
    rdf_is_bnode(R),
    rdf(R, owl:onProperty, P0),
    rdf_reachable(P0, rdfs:subPropertyOf, P),
    rdf(R, owl:someValuesFrom, V).

%!  kb_main_role(?Class, ?Role) is nondet.
%
%   Role is the part role of the main part (the main vertex of the graph
%   model) of furniture of Class, from the ontology's domus:mainPart
%   restrictions, e.g. `kb_main_role(dining_table, top)`.
%
%   @error type_error(atom, Class) for a Class that is neither unbound nor
%   an atom.

kb_main_role(Class, Role) :-
    class_arg(Class, kb_main_role/2),
    atom(Class),
    !,
    memo_solutions(main_role(Class), Role, main_role_(Class, Role), Roles),
    member(Role, Roles).
kb_main_role(Class, Role) :-
    main_role_(Class, Role).

main_role_(Class, Role) :-
    kb_furniture_class(Class),
    kb_class_iri(Class, C),
    rdf_global_id(domus:mainPart, MP),
    restriction(C, MP, R),
    rdf_global_id(domus:Role, R).

%!  kb_soft_role(?Role) is nondet.
%
%   Role is a soft part role (a subclass of domus:soft_part: mattress,
%   cushion): not a supporting surface whatever its measured flatness.

kb_soft_role(Role) :-
    atom(Role),
    !,
    memo_solutions(soft_role(Role), x, soft_role_(Role), Xs),
    Xs \== [].
kb_soft_role(Role) :-
    soft_role_(Role).

soft_role_(Role) :-
    rdf_global_id(domus:soft_part, Soft),
    (   atom(Role)
    ->  kb_class_iri(Role, R),
        rdf_reachable(R, rdfs:subClassOf, Soft)
    ;   rdf_reachable(R, rdfs:subClassOf, Soft),
        R \== Soft,
        rdf_global_id(domus:Role, R)
    ).

%!  kb_affordance(?Affordance) is nondet.
%
%   Affordance is an affordance class (subclass of domus:affordance):
%   `supporting`, `sitting`, `lying`, ...

kb_affordance(A) :-
    rdf_global_id(domus:affordance, Top),
    rdf_reachable(I, rdfs:subClassOf, Top),
    I \== Top,
    rdf_global_id(domus:A, I).

%!  kb_class_affords(?Class, ?Affordance) is nondet.
%!  kb_class_affords(?Class, ?Affordance, -Via) is nondet.
%
%   Furniture of Class affords Affordance: the ontology gives the class (or
%   a superclass) a main part whose role has a domus:hasAffordance
%   restriction of Affordance or a subclass of it (Via = role(Role)), or
%   the class itself has such a restriction (Via = class).  Each pair is
%   given once.
%
%   @error type_error(atom, Class) for a Class that is neither unbound nor
%   an atom.

kb_class_affords(Class, Affordance) :-
    class_arg(Class, kb_class_affords/2),
    kb_class_affords(Class, Affordance, _).

kb_class_affords(Class, Affordance, Via) :-
    class_arg(Class, kb_class_affords/3),
    atom(Class), atom(Affordance),
    !,
    memo_solutions(affords(Class, Affordance), Via, class_affords_(Class, Affordance, Via), Vias),
    member(Via, Vias).
kb_class_affords(Class, Affordance, Via) :-
    class_affords_(Class, Affordance, Via).

class_affords_(Class, Affordance, Via) :-
    kb_furniture_class(Class),
    kb_class_iri(Class, C),
    findall(A-V, class_affords_iri(C, A, V), Pairs0),
    sort(1, @<, Pairs0, Pairs),      % one Via per affordance
    member(AI-Via, Pairs),
    rdf_global_id(domus:Affordance, AI).

class_affords_iri(C, A, Via) :-
    rdf_global_id(domus:hasAffordance, HA),
    rdf_global_id(domus:mainPart, MP),
    (   restriction(C, MP, R),
        restriction(R, HA, A0),
        rdf_global_id(domus:Role, R),
        Via = role(Role)
    ;   restriction(C, HA, A0),
        Via = class
    ),
    rdf_reachable(A0, rdfs:subClassOf, A),
    rdf_global_id(domus:affordance, Top),
    A \== Top.

%!  kb_component_class(?Type, ?Class) is nondet.
%
%   Type is a component type of domus_extract/3 (`horizontal`, `vertical`,
%   `leg`) and Class its ontology class (`horizontal_plane`, ...).

kb_component_class(Type, Class) :-
    rdf_global_id(domus:componentType, P),
    rdf(C, P, TypeLit),
    TypeLit = TypeS^^_,
    atom_string(Type, TypeS),
    rdf_global_id(domus:Class, C).

%!  kb_external_class(?Class, ?IRI) is nondet.
%
%   IRI is a KnowRob / SOMA / DUL class that the Domus class Class is
%   declared equivalent to (owl:equivalentClass) or related to
%   (rdfs:seeAlso).

kb_external_class(Class, IRI) :-
    class_arg(Class, kb_external_class/2),
    (   atom(Class) -> kb_class_iri(Class, C) ; true ),
    (   rdf(C, owl:equivalentClass, IRI)
    ;   rdf(C, rdfs:seeAlso, IRI)
    ),
    \+ rdf_is_bnode(IRI),
    rdf_global_id(domus:Class, C).

                 /*******************************
                 *      OBJECT FOOTPRINTS       *
                 *******************************/

%!  object_footprint(?Object, ?Shape) is nondet.
%
%   The footprint of a household object the robot puts down, on the
%   supporting surface: `circle(DiameterM)` or `box(WidthM, DepthM)`
%   [m].  Extensible: add clauses to the multifile, dynamic predicate
%   domus_kb:footprint/2, e.g.
%
%   ```
%   :- multifile domus_kb:footprint/2.
%   domus_kb:footprint(vase, circle(0.15)).
%   ```

:- multifile footprint/2.
:- dynamic footprint/2.

footprint(glass,  circle(0.08)).
footprint(cup,    circle(0.09)).
footprint(plate,  circle(0.27)).
footprint(book,   box(0.17, 0.24)).
footprint(laptop, box(0.34, 0.24)).

object_footprint(Object, Shape) :-
    footprint(Object, Shape).

%!  object_radius(+Object, -RadiusM) is det.
%
%   RadiusM is the radius of the smallest disc holding Object's footprint
%   [m].  A free spot for Object is a disc of that radius (plus the
%   clearance) with no clutter.
%
%   @error existence_error(object_footprint, Object) for an object without
%   a footprint fact; domain_error(object_footprint, Object-Shape) for a
%   footprint that is not circle(D) or box(W, D) with sizes in (0, 20] m.

object_radius(Object, R) :-
    must_be(atom, Object),
    (   footprint(Object, Shape)
    ->  (   shape_radius(Shape, R0), R0 > 0          % sizes within 20 m: R0 < 14.2 m
        ->  R = R0
        ;   format(string(Msg), "the footprint of ~w is circle(D) or box(W, D), sizes in (0, 20] m", [Object]),
            throw(error(domain_error(object_footprint, Object-Shape), context(object_radius/2, Msg)))
        )
    ;   throw(error(existence_error(object_footprint, Object),
                    context(object_radius/2,
                            "no footprint for this object; add domus_kb:footprint/2")))
    ).

shape_radius(circle(D), R) :- number(D), D > 0, D =< 20, R is D / 2.
shape_radius(box(W, D), R) :- number(W), number(D), W > 0, D > 0, W =< 20, D =< 20, R is sqrt(W*W + D*D) / 2.

                 /*******************************
                 *           SETTINGS           *
                 *******************************/

% setting_spec(Name, Type, Default, Doc)
setting_spec(max_tilt_deg,       float_range(0, 90),  10.0,
             "a supporting surface's normal is within this angle of vertical [deg]").
setting_spec(max_flat_dev,       float_range(0, 1),   0.012,
             "largest noise-corrected height deviation of a flat surface [m]").
setting_spec(reach_min,          float_range(0, 5),   0.30,
             "lowest surface the robot puts things on [m above the floor]").
setting_spec(reach_max,          float_range(0, 5),   1.30,
             "highest surface the robot puts things on [m above the floor]").
setting_spec(clutter_margin,     float_range(0, 1),   0.03,
             "free gap kept between a put-down object and clutter [m]").
setting_spec(edge_margin,        float_range(0, 1),   0.05,
             "free gap kept between a put-down object and a surface edge [m]").
setting_spec(unrecognised,       boolean,             false,
             "offer surfaces of furniture the ontology says nothing about (class unknown) on geometry alone").
setting_spec(occupancy_cell,     float_range(0.005, 0.2), 0.02,
             "cell of the occupancy grid above surfaces [m]").
setting_spec(clutter_min,        float_range(0, 1),   0.01,
             "points at least this far above a surface are clutter [m]").
setting_spec(clutter_max,        float_range(0, 2),   0.30,
             "points at most this far above a surface are clutter [m]").
setting_spec(gate,               float_range(0, 10),  0.5,
             "a detection of the same class within this distance is the same instance [m]").
setting_spec(missing_after,      int_range(1, 1000),  2,
             "unseen while expected in view this many times: missing [observations]").
setting_spec(remove_after,       int_range(1, 1000),  4,
             "unseen while expected in view this many times: removed [observations]").
setting_spec(max_floor_offset,   float_range(0, 10),  0.05,
             "a map <- base pose's z translation up to this is drift of the floor's height, taken as 0; more is refused [m]").
setting_spec(fov_h_deg,          float_range(1, 180), 57.0,
             "horizontal field of view of the sensor [deg]").
setting_spec(fov_v_deg,          float_range(1, 180), 43.0,
             "vertical field of view of the sensor [deg]").
setting_spec(view_min_range,     float_range(0, 100), 0.5,
             "nearest range at which furniture is expected to be seen [m]").
setting_spec(view_max_range,     float_range(0, 100), 4.5,
             "farthest range at which furniture is expected to be seen [m]").

:- dynamic setting_value/2.

%!  kb_setting(?Name, ?Value) is nondet.
%
%   The current value of a setting of the knowledge base.  Settings (units
%   in the name or listed here):
%
%     - max_tilt_deg: 10.  Supporting surface normal within this angle of
%       vertical [deg] (cad-decomposition paper, VII.C).
%     - max_flat_dev: 0.012.  Flatness: the surface's height deviation,
%       less the depth noise expected at its range, at most this [m].
%     - reach_min, reach_max: 0.30, 1.30.  The surface heights the robot
%       can put things on [m].
%     - clutter_margin, edge_margin: 0.03, 0.05.  Gaps kept around a
%       put-down object to clutter and to the surface's edge [m].
%     - unrecognised: false.  Whether supporting_surface/2 and
%       place_for/4 offer surfaces of furniture whose class has no main
%       part in the ontology (recognition's `unknown`), judged on their
%       measurements alone.
%     - occupancy_cell: 0.02.  Cell of the grid above surfaces [m].
%     - clutter_min, clutter_max: 0.01, 0.30.  Points this high above a
%       surface are clutter [m].
%     - gate: 0.5.  Same-class detections within this distance are one
%       instance [m].
%     - missing_after, remove_after: 2, 4.  Observations in which an
%       instance is expected in view but not seen before it is marked
%       missing / removed.
%     - fov_h_deg, fov_v_deg: 57, 43.  Sensor field of view [deg].
%     - view_min_range, view_max_range: 0.5, 4.5.  Ranges at which
%       furniture is expected to be seen [m].

kb_setting(Name, Value) :-
    setting_spec(Name, _, Default, _),
    (   setting_value(Name, V0)
    ->  Value = V0
    ;   Value = Default
    ).

%!  kb_set_setting(+Name, +Value) is det.
%
%   Changes a setting for this process.
%
%   @error domain_error(kb_setting, Name) for an unknown setting.
%   @error type_error(number, Value) (type_error(integer, Value) for
%   missing_after and remove_after, type_error(boolean, Value) for
%   `unrecognised`), domain_error(Name, Value) for a bad value (NaN and
%   infinities are out of every range).
%   @error domain_error(Name, Value) for a bound on the wrong side of its
%   partner: reach_min < reach_max, clutter_min < clutter_max,
%   view_min_range < view_max_range, missing_after =< remove_after.  To
%   move both, set first the one that makes room.

kb_set_setting(Name, Value) :-
    must_be(atom, Name),
    (   setting_spec(Name, Type, _, _)
    ->  check_setting_value(Type, Name, Value, V, kb_set_setting/2),
        check_setting_order(Name, V),
        retractall(setting_value(Name, _)),
        assertz(setting_value(Name, V))
    ;   throw(error(domain_error(kb_setting, Name),
                    context(kb_set_setting/2, "unknown setting")))
    ).

%!  kb_check_setting(+Name, +Value) is det.
%
%   Checks Value's type and range for setting Name as kb_set_setting/2
%   does, without changing it: the map's and the queries' options that
%   override a setting (gate(M), max_tilt_deg(D), ...) are checked with it.
%   Unlike kb_set_setting/2 it does not compare Value with the partner of
%   a bounded pair (reach_min and reach_max, ...): options override such
%   pairs together, and their callers check the two against each other.
%
%   @error as kb_set_setting/2.

kb_check_setting(Name, Value) :-
    kb_check_setting(Name, Value, kb_check_setting/2).

%!  kb_check_setting(+Name, +Value, +Context) is det.
%
%   As kb_check_setting/2, with Context (a predicate indicator such as
%   perceive/3) in the error's context(Context, Message): the predicate
%   whose option held Value, so that the message names what the user
%   called.
%
%   @error as kb_set_setting/2.

kb_check_setting(Name, Value, Context) :-
    must_be(atom, Name),
    (   setting_spec(Name, Type, _, _)
    ->  check_setting_value(Type, Name, Value, _, Context)
    ;   throw(error(domain_error(kb_setting, Name),
                    context(Context, "unknown setting")))
    ).

%!  kb_reset_settings is det.
%
%   Back to the defaults.

kb_reset_settings :-
    retractall(setting_value(_, _)).

% check_setting_value(+Type, +Name, +Value, -V, +PI): V is Value as setting Name stores it.
% NaN, an infinity or an integer too large for a float are out of every range (no arithmetic
% error).
check_setting_value(float_range(L, H), Name, Value, V, PI) :-
    must_be(number, Value),
    (   float(Value) -> V = Value
    ;   catch(V is float(Value), _, V = inf)
    ),
    (   V >= L, V =< H                  % false for NaN
    ->  true
    ;   format(string(Msg), "setting ~w must be in [~w, ~w]", [Name, L, H]),
        throw(error(domain_error(Name, Value), context(PI, Msg)))
    ).
check_setting_value(boolean, _Name, Value, Value, _) :-
    must_be(boolean, Value).
check_setting_value(int_range(L, H), Name, Value, Value, PI) :-
    must_be(integer, Value),
    (   Value >= L, Value =< H
    ->  true
    ;   format(string(Msg), "setting ~w must be in [~w, ~w]", [Name, L, H]),
        throw(error(domain_error(Name, Value), context(PI, Msg)))
    ).

% Settings that bound a range from below and above: setting_order(Low, High, Strict).
setting_order(reach_min, reach_max, strict).
setting_order(clutter_min, clutter_max, strict).
setting_order(view_min_range, view_max_range, strict).
setting_order(missing_after, remove_after, loose).

% check_setting_order(+Name, +V): V for setting Name keeps it on its side of its partner's
% current value (a lower bound below the upper one): a pair set the other way round would make
% every later perceive or place_for fail.  Set the partner first to move both.
check_setting_order(Name, V) :-
    forall(setting_order(Name, Other, Kind), ordered(Name, V, below, Other, Kind)),
    forall(setting_order(Other, Name, Kind), ordered(Name, V, above, Other, Kind)).

ordered(Name, V, Rel, Other, Kind) :-
    kb_setting(Other, W),
    (   in_order(Rel, Kind, V, W)
    ->  true
    ;   ( Kind == strict -> Or = "" ; Or = " or equal to it" ),
        format(string(Msg), "setting ~w must be ~w ~w (now ~w)~w; set ~w first to move both",
               [Name, Rel, Other, W, Or, Other]),
        throw(error(domain_error(Name, V), context(kb_set_setting/2, Msg)))
    ).

in_order(below, strict, V, W) :- V < W.
in_order(below, loose, V, W) :- V =< W.
in_order(above, strict, V, W) :- V > W.
in_order(above, loose, V, W) :- V >= W.
