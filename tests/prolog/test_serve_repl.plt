% `domus repl`: the interactive session opens with library(domus) loaded, prints its banner,
% answers queries, and help/1 shows the pldoc of every exported predicate.
:- use_module(library(plunit)).
:- use_module(library(process)).
:- use_module(library(readutil)).
:- use_module(library(lists)).

% repl(+Args, +Input, -Out, -Err, -Status): runs `domus repl Args` with Input on stdin.
repl(Args, Input, Out, Err, Status) :-
    getenv('DOMUS_CLI', Cli),
    process_create(Cli, [repl|Args],
                   [stdin(pipe(In)), stdout(pipe(O)), stderr(pipe(E)), process(Pid)]),
    format(In, "~s", [Input]),
    close(In),
    read_string(O, _, Out),           % the stderr output (banner, messages) is small: no
    read_string(E, _, Err),           % deadlock reading the pipes one after the other
    process_wait(Pid, exit(Status)),
    close(O), close(E).

:- begin_tests(domus_repl, [condition(getenv('DOMUS_CLI', _))]).

test(banner_and_a_query) :-
    repl([], "domus_default_options(load, O), length(O, N).\n", Out, Err, Status),
    assertion(Status == 0),
    assertion(sub_string(Err, _, _, _, "library(domus), the world map")),
    assertion(sub_string(Err, _, _, _, "?- domus_load_cloud(")),
    assertion(sub_string(Err, _, _, _, "?- place_for(glass, Surface, Point).")),
    assertion(sub_string(Err, _, _, _, "?- help(place_for/3)")),
    assertion(sub_string(Out, _, _, _, "N = 7.")).

% The banner's first queries, as a user types them: perceive the bundled office frame, ask where
% the glass goes (the dining table, 0.75-0.85 m high).
test(the_banner_queries_find_the_table) :-
    repl(['--no-banner'],
         "domus_load_cloud('data/pcl/office1.pcd', C), perceive_cloud(C, identity, []).\n\c
          place_for(glass, S, point(_, _, Z)), format(\"glass ~w ~3f~n\", [S, Z]).\n",
         Out, _, Status),
    assertion(Status == 0),
    assertion(sub_string(Out, _, _, _, "glass dining_table_1 0.8")).

test(a_banner_query_runs_on_the_bundled_frame) :-
    repl(['--no-banner'],
         "domus_load_cloud('data/pcl/office1.pcd', C), domus_extract(C, Cs, []), \c
          member(component(h0, horizontal, Ps), Cs), memberchk(height(H), Ps), \c
          format(\"h0 ~3f~n\", [H]).\n",
         Out, Err, Status),
    assertion(Status == 0),
    assertion(\+ sub_string(Err, _, _, _, "library(domus) is loaded")),
    assertion(sub_string(Out, _, _, _, "h0 0.810")).

test(help_for_every_export) :-
    Goal = "use_module(library(domus_serve)), \c
            forall(( member(M, [domus, domus_serve, domus_kb, domus_map, domus_queries]), module_property(M, exports(E)), member(P, E) ), \c
                   ( with_output_to(string(S), help(P)), \c
                     ( sub_string(S, _, _, _, \" is \") -> format(\"HELP ~q~n\", [P]) \c
                     ; format(\"NOHELP ~q~n\", [P]) ) )).\n",
    repl(['--no-banner'], Goal, Out, _, Status),
    assertion(Status == 0),
    assertion(\+ sub_string(Out, _, _, _, "NOHELP")),
    assertion(sub_string(Out, _, _, _, "HELP domus_extract/3")),
    assertion(sub_string(Out, _, _, _, "HELP domus_serve/1")),
    assertion(sub_string(Out, _, _, _, "HELP place_for/3")),
    assertion(sub_string(Out, _, _, _, "HELP map_attach/1")).

:- end_tests(domus_repl).
