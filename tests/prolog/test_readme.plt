/*  The README's examples are tests, so the docs cannot drift from the code:

    - every `?- Goal.` line of a ```prolog block must succeed;
    - every line of a ```sh block that starts with `domus ` must exit with status 0 when run
      with the built command (DOMUS_CLI); `scripts/...` and `swipl ...` lines are the set-up
      commands themselves and are not run here;
    - the ```json block is the shape of `domus extract --json`: every key it shows must be in
      the real output, with a value of the same JSON type.
*/
:- use_module(library(plunit)).
:- use_module(library(readutil)).
:- use_module(library(process)).
:- use_module(library(http/json)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(domus)).

readme_blocks(Blocks) :-
    read_file_to_string('README.md', Text, []),
    split_string(Text, "\n", "", Lines),
    blocks(Lines, Blocks).

% blocks(+Lines, -Blocks): Blocks is a list of Lang-BodyLines for each fenced block.
blocks([], []).
blocks([L|Ls], Blocks) :-
    (   string_concat("```", Lang0, L), Lang0 \== ""
    ->  string_code(1, Lang0, _),
        normalize_space(atom(Lang), Lang0),
        fence_body(Ls, Body, Rest),
        Blocks = [Lang-Body|Blocks1],
        blocks(Rest, Blocks1)
    ;   string_concat("```", "", L)
    ->  fence_body(Ls, _, Rest),
        blocks(Rest, Blocks)
    ;   blocks(Ls, Blocks)
    ).

fence_body([], [], []).
fence_body([L|Ls], Body, Rest) :-
    (   sub_string(L, 0, _, _, "```")
    ->  Body = [], Rest = Ls
    ;   Body = [L|Body1],
        fence_body(Ls, Body1, Rest)
    ).

prolog_goal(Goal) :-
    readme_blocks(Blocks),
    member(prolog-Lines, Blocks),
    member(Line, Lines),
    string_concat("?- ", GoalText, Line),
    Goal = GoalText.

cli_line(Line) :-
    readme_blocks(Blocks),
    member(sh-Lines, Blocks),
    member(Line, Lines),
    sub_string(Line, 0, _, _, "domus ").

domus_cli(CLI) :-
    (   getenv('DOMUS_CLI', CLI)
    ->  true
    ;   CLI = 'build/bin/domus'
    ).

run_cli(Line, Status) :-
    domus_cli(CLI),
    sub_string(Line, 6, _, 0, Args),
    format(string(Cmd), "~w ~w", [CLI, Args]),
    make_directory_path(out),
    process_create(path(sh), ['-c', Cmd],
                   [stdout(null), stderr(pipe(Err)), process(Pid)]),
    read_string(Err, _, ErrText),
    close(Err),
    process_wait(Pid, Status),
    (   Status == exit(0)
    ->  true
    ;   format(user_error, "README command failed: ~s~n~s~n", [Cmd, ErrText])
    ).

cli_json(Args, Dict) :-
    domus_cli(CLI),
    process_create(CLI, Args, [stdout(pipe(Out)), stderr(null), process(Pid)]),
    json_read_dict(Out, Dict),
    read_string(Out, _, Rest),
    close(Out),
    process_wait(Pid, exit(0)),
    normalize_space(string(""), Rest).    % nothing but the one object on stdout

% same_shape(+Example, +Real): every key of Example is in Real with a value of the same kind.
same_shape(E, R) :-
    is_dict(E), !,
    is_dict(R),
    forall(get_dict(K, E, EV),
           (   get_dict(K, R, RV)
           ->  same_shape(EV, RV)
           ;   format(user_error, "README JSON key ~w missing in the output~n", [K]),
               fail
           )).
same_shape(E, R) :-
    is_list(E), !,
    is_list(R),
    (   E = [E1|_], R = [R1|_]
    ->  same_shape(E1, R1)
    ;   true
    ).
same_shape(E, R) :- number(E), !, number(R).
same_shape(E, R) :- string(E), !, string(R).
same_shape(E, R) :- atom(E), !, atom(R).

:- begin_tests(readme).

test(has_examples) :-
    findall(G, prolog_goal(G), Gs), length(Gs, NG), NG >= 5,
    findall(L, cli_line(L), Ls), length(Ls, NL), NL >= 5.

test(prolog_goal, [forall(prolog_goal(GoalText))]) :-
    term_string(Goal, GoalText, [module(user)]),
    (   catch(user:once(Goal), E, (print_message(error, E), fail))
    ->  true
    ;   format(user_error, "README goal failed: ~s~n", [GoalText]),
        fail
    ).

test(cli_line, [forall(cli_line(Line))]) :-
    run_cli(Line, Status),
    assertion(Status == exit(0)).

test(json_shape) :-
    readme_blocks(Blocks),
    once(member(json-Lines, Blocks)),
    atomic_list_concat(Lines, '\n', Text),
    atom_json_dict(Text, Example, []),
    cli_json(['extract', 'data/pcl/office1.pcd', '--json'], Real),
    same_shape(Example, Real),
    length(Real.components, N),
    N > 0.

:- end_tests(readme).
