% The JSON service (prolog/domus_serve.pl) through a real HTTP client on loopback: answers,
% malformed JSON, oversized bodies, forbidden goals, a query over the time limit, 8 clients at
% once, /perceive with a real cloud, and the `domus serve` command as a separate process.
:- use_module(library(plunit)).
:- use_module(library(http/http_open)).
:- use_module(library(http/json)).
:- use_module(library(process)).
:- use_module(library(readutil)).
:- use_module(library(socket)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(domus)).
:- use_module(library(domus_serve)).

% Questions and hooks of a test knowledge base.
:- multifile domus_serve:question/1, domus_serve:perceive/2, domus_serve:perceive/3, domus_serve:map_json/1.
domus_serve:question(test_point(_, _)).
domus_serve:question(test_square(_, _)).
domus_serve:question(test_slow(_)).
domus_serve:question(test_many(_)).
domus_serve:question(test_error(_)).
domus_serve:question(test_deep(_, _)).
domus_serve:question(test_point(only_this, _)).

test_point(a, point(1.0, 2.0, 3.5)).
test_point(b, point(-1, 0.25, 0)).
test_square(N, S) :- S is N * N.
test_slow(done) :- sleep(5).
test_many(X) :- between(1, 1000, X).
test_error(X) :- atom_length(X, _).
test_deep(0, leaf) :- !.
test_deep(N, f(T)) :- N1 is N - 1, test_deep(N1, T).

:- dynamic perceived/2.
domus_serve:perceive(File, Pose) :-
    domus_load_cloud(File, Cloud),
    domus_cloud_property(Cloud, valid_points(N)),
    assertz(user:perceived(N, Pose)).
:- dynamic perceived_with/2.
domus_serve:perceive(File, _Pose, Options) :-
    memberchk(load(L), Options),
    domus_load_cloud(File, Cloud, L),
    domus_cloud_property(Cloud, valid_points(N)),
    assertz(user:perceived_with(N, Options)).
domus_serve:map_json(json([furniture=Fs])) :-
    findall(json([valid_points=N]), user:perceived(N, _), Fs).

:- dynamic port/1.

root_dir(Root) :-
    source_file(port(_), File),
    file_directory_name(File, Tests),
    file_directory_name(Tests, TestsDir),
    file_directory_name(TestsDir, Root).

start :-
    (   port(_)
    ->  true
    ;   domus_serve([port(P), time_limit(0.5), max_body(4096), max_upload(3000000),
                     max_solutions(100), workers(8)]),
        assertz(port(P))
    ).

url(Path, URL) :-
    port(P),
    format(atom(URL), "http://127.0.0.1:~w~w", [P, Path]).

% request(+Method, +Path, +Body, -Status, -JSON): Body a string or none.
request(Port, Method, Path, Body, Status, JSON) :-
    format(atom(URL), "http://127.0.0.1:~w~w", [Port, Path]),
    (   Body == none
    ->  Opts = [method(Method)]
    ;   Body = file(F)
    ->  Opts = [post(file(F))]
    ;   Opts = [post(string(Body))]
    ),
    setup_call_cleanup(
        http_open(URL, In, [status_code(Status)|Opts]),
        json_read_dict(In, JSON, [value_string_as(string)]),
        close(In)).

request(Method, Path, Body, Status, JSON) :-
    port(P),
    request(P, Method, Path, Body, Status, JSON).

ask(Query, Status, JSON) :-
    format(string(Body), "{\"query\": ~q}", [Query]),
    request(post, '/ask', Body, Status, JSON).

:- begin_tests(domus_serve, [setup(start)]).

% A second service on the port in use fails and leaves the running one's settings (its time
% limit was changed before the port was found taken); out-of-range options are domain errors.
test(second_service_on_a_taken_port_changes_nothing) :-
    port(P),
    catch(domus_serve([port(P), time_limit(7)]), E, true),
    assertion(nonvar(E)),
    domus_serve:setting(time_limit, T),
    assertion(T =:= 0.5),
    catch(domus_serve([workers(0)]), E2, true),
    assertion(subsumes_term(error(domain_error(between(1, 256), 0), _), E2)),
    catch(domus_serve([port(-1)]), E3, true),
    assertion(subsumes_term(error(domain_error(between(0, 65535), -1), _), E3)).

% JSON's escaped surrogate pairs are one character (they were refused: "cannot represent"); a
% lone surrogate is no text (it was taken, and the reply was not UTF-8).
test(json_surrogates) :-
    request(post, '/ask', "{\"query\": \"test_error('\\ud83d\\ude00')\"}", S1, J1),
    assertion(S1 == 200),
    assertion(J1.solutions =@= [_{}]),
    request(post, '/ask', "{\"query\": \"test_error('\\ud800')\"}", S2, _),
    assertion(S2 == 400).

% The answer to a query refused is its status and error reply, not the thrown http_error.
test(answer_of_a_refused_query) :-
    domus_serve_answer("halt", S1, json(R1)),
    assertion(S1 == 403), assertion(memberchk(error=forbidden, R1)),
    domus_serve_answer("place_for(", S2, json(R2)),
    assertion(S2 == 400), assertion(memberchk(error=syntax_error, R2)),
    catch(domus_serve_answer(_, _, _), E, true),
    assertion(subsumes_term(error(instantiation_error, _), E)),
    domus_serve_answer("place_for(glass, S, P). halt", S3, json(R3)),   % the rest was dropped
    assertion(S3 == 400), assertion(memberchk(error=syntax_error, R3)),
    X = f(X),                                                       % converting it never ended
    domus_serve_json(X, JX),
    assertion(JX == "<cyclic term>").

% NaN and infinities are JSON null wherever they stand (a point's NaN gave [NaN, 0, 0], no JSON;
% a NaN elsewhere gave the string "null").
test(json_of_non_finite_numbers) :-
    NaN is nan,
    domus_serve_json(point(NaN, 0, 1.5), J),
    assertion(J == [@(null), 0, 1.5]),
    domus_serve_json([NaN, f(NaN)], J2),
    assertion(J2 == [@(null), json([name="f", args=[@(null)]])]),
    with_output_to(string(Text), json_write(current_output, J, [width(0)])),
    atom_string(TextA, Text),
    atom_json_term(TextA, Back, []),                % read back: JSON null, not a string
    assertion(Back == [@(null), 0, 1.5]).

test(health) :-
    request(get, '/health', none, 200, J),
    assertion(J.status == "ok"),
    assertion(memberchk("test_point/2", J.questions)),
    assertion(memberchk("domus_default_options/2", J.questions)).

test(answers_in_the_domus_ask_form) :-
    ask("test_point(K, P)", 200, J),
    assertion(J =@= _{solutions: [_{'K': "a", 'P': [1.0, 2.0, 3.5]},
                                  _{'K': "b", 'P': [-1, 0.25, 0]}]}).

test(a_domus_predicate) :-
    ask("domus_default_options(load, Options)", 200, J),
    domus_default_options(load, Expected),
    length(Expected, N),
    J.solutions = [S],
    length(S.'Options', N),
    S.'Options' = [First|_],
    Expected = [E1|_],
    E1 =.. [Name, Value],
    atom_string(Name, NameS),
    assertion(First =@= _{name: NameS, args: [Value]}).

test(underscore_variables_hidden) :-
    ask("test_point(_K, P)", 200, J),
    J.solutions = [S|_],
    assertion(dict_keys(S, ['P'])).

test(no_solution) :-
    ask("test_point(c, P)", 200, J),
    assertion(J.solutions == []).

test(truncated) :-
    ask("test_many(X)", 200, J),
    length(J.solutions, N),
    assertion(N == 100),
    assertion(J.truncated == true),
    J.solutions = [First|_],
    assertion(First.'X' == 1).

test(malformed_json) :-
    forall(member(Body, ["{\"query\": ", "not json", "{\"query\": \"test_point(a,P)\"} trailing", ""]),
           ( request(post, '/ask', Body, Status, J),
             assertion(Status == 400),
             assertion(J.error == "malformed_json") )).

test(no_query_string) :-
    forall(member(Body, ["{\"q\": \"test_point(a,P)\"}", "{\"query\": 42}", "[1,2]"]),
           ( request(post, '/ask', Body, Status, J),
             assertion(Status == 400),
             assertion(J.error == "bad_request") )).

test(syntax_error) :-
    ask("test_point(a, P", 400, J),
    assertion(J.error == "syntax_error").

% A term nested 15,000 deep overflowed the C stack of the parsing HTTP worker and killed the
% server; deeper than 1,000 (here 1,200, within this server's 4 KB body) is refused before
% parsing, and the server still answers.
test(too_deeply_nested) :-
    length(Opens, 1200), maplist(=("("), Opens),
    length(Closes, 1200), maplist(=(")"), Closes),
    append([Opens, ["a"], Closes], Parts),
    atomics_to_string(Parts, Deep),
    ask(Deep, 400, J),
    assertion(J.error == "bad_request"),
    assertion(sub_string(J.message, _, _, _, "1200 deep")),
    ask("test_point(c, P)", 200, _).

test(forbidden_goals) :-
    forall(member(Q, ["halt", "shell('touch /tmp/domus_serve_pwned')", "X",
                      "test_point(a, P), halt", "(halt ; test_point(a, P))",
                      "user:test_point(a, P)", "call(test_point(a, P))",
                      "domus_load_cloud('/etc/passwd', C)", "assertz(domus_serve:question(_))"]),
           ( ask(Q, Status, J),
             assertion(Status-Q == 403-Q),
             assertion(J.error == "forbidden") )),
    assertion(\+ exists_file('/tmp/domus_serve_pwned')),
    assertion(\+ domus_serve:question(assertz(_))),
    ask("test_square(3, S)", 200, _).           % still serving

test(question_errors_are_400) :-
    ask("test_error(X)", 400, J),
    assertion(J.error == "bad_request"),
    assertion(sub_string(J.message, _, _, _, "not sufficiently instantiated")).

test(too_long_query, [true(T < 3.0)]) :-
    get_time(T0),
    ask("test_slow(X)", Status, J),
    get_time(T1),
    T is T1 - T0,
    assertion(Status == 504),
    assertion(J.error == "time_limit").

test(oversized_body) :-
    length(Cs, 10000), maplist(=(0'a), Cs), string_codes(Pad, Cs),
    format(string(Body), "{\"query\": \"test_point(a, P)\", \"pad\": \"~s\"}", [Pad]),
    request(post, '/ask', Body, Status, J),
    assertion(Status == 413),
    assertion(J.error == "too_large").

test(wrong_method_and_path) :-
    request(get, '/ask', none, 405, J1),
    assertion(J1.error == "method_not_allowed"),
    request(get, '/nowhere', none, 404, J2),
    assertion(J2.error == "not_found").

% raw_exchange(+Bytes, -Reply): Bytes sent as they are on a new connection, the whole reply
% (the server closes the connection after it).
raw_exchange(Bytes, Reply) :-
    port(P),
    setup_call_cleanup(
        tcp_connect(localhost:P, Stream, []),
        ( set_stream(Stream, encoding(octet)),
          format(Stream, "~s", [Bytes]), flush_output(Stream),
          read_string(Stream, _, Reply) ),
        close(Stream, [force(true)])).

reply_body(Reply, Status, JSON) :-
    sub_string(Reply, 9, 3, _, S), number_string(Status, S),
    sub_string(Reply, B, 4, _, "\r\n\r\n"), !,
    B1 is B + 4, sub_string(Reply, B1, _, 0, Body),
    (   Body == "" -> JSON = none ; atom_json_dict(Body, JSON, [value_string_as(string)]) ).

test(requests_that_are_not_http_get_json_errors) :-
    % answered by the HTTP layer before any handler: JSON like every other error, not HTML
    raw_exchange("GARBAGE\r\n\r\n", R1),
    reply_body(R1, 400, J1),
    assertion(J1.error == "bad_request"),
    assertion(sub_string(J1.message, _, _, _, "GARBAGE")),
    assertion(sub_string(R1, _, _, _, "Content-Type: application/json")),
    raw_exchange("GET /health HTTP/1.1\r\nHost: x\r\nno colon here\r\n\r\n", R2),
    reply_body(R2, 400, J2),
    assertion(J2.error == "bad_request").

% Expect: 100-continue (curl's way for bodies over 1 MB): told to go on before the body is sent
% (curl waited a second otherwise), or refused at once when the body is too large.
test(expect_100_continue) :-
    port(P),
    Query = "{\"query\": \"test_square(7, S)\"}",
    string_length(Query, Len),
    setup_call_cleanup(
        tcp_connect(localhost:P, Stream, []),
        ( set_stream(Stream, encoding(octet)),
          format(Stream, "POST /ask HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Length: ~d\r\nExpect: 100-continue\r\n\r\n", [Len]),
          flush_output(Stream),
          read_line_to_string(Stream, Interim),
          read_line_to_string(Stream, Blank),
          format(Stream, "~s", [Query]), flush_output(Stream),
          read_string(Stream, _, Reply) ),
        close(Stream, [force(true)])),
    split_string(Interim, "", "\r", [I]),
    split_string(Blank, "", "\r", [B]),
    assertion(I == "HTTP/1.1 100 Continue"),
    assertion(B == ""),
    reply_body(Reply, 200, J),
    J.solutions = [S49],
    assertion(S49.'S' == 49),
    % too large (max_body 4096): the 413 comes without the body being sent, and no 100 first
    raw_exchange("POST /ask HTTP/1.1\r\nHost: x\r\nContent-Length: 5000\r\nExpect: 100-continue\r\n\r\n", R2),
    reply_body(R2, 413, J2),
    assertion(J2.error == "too_large").

% A body that stops before its Content-Length: 408 after the connection's 10 s, not a 500
% naming the socket's stream.
test(body_that_stops) :-
    raw_exchange("POST /ask HTTP/1.1\r\nHost: x\r\nContent-Length: 100\r\n\r\n{\"query\":", R),
    reply_body(R, 408, J),
    assertion(J.error == "request_timeout"),
    assertion(\+ sub_string(J.message, _, _, _, "<stream>")).

% An answer nested deeper than 1000 levels is cut there with a marker, as the C++ API's are; a
% 100,000-deep one took a minute to write before (its cyclic test ran again at every level).
test(deep_answer_cut_at_1000_levels, [true(T < 3.0)]) :-
    get_time(T0),
    ask("test_deep(100000, T)", 200, J),
    get_time(T1),
    T is T1 - T0,
    J.solutions = [S],
    depth_of(S.'T', 0, D, Leaf),
    assertion(D == 1001),
    assertion(Leaf == "<term nested more than 1000 deep>").

depth_of(J, D0, D, Leaf) :-
    (   is_dict(J), get_dict(args, J, [A])
    ->  D1 is D0 + 1, depth_of(A, D1, D, Leaf)
    ;   D = D0, Leaf = J
    ).

test(head_of_a_get_path) :-
    raw_exchange("HEAD /health HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n", R1),
    reply_body(R1, 200, B1),
    assertion(B1 == none),                      % the headers of GET /health, no body
    raw_exchange("HEAD /ask HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n", R2),
    reply_body(R2, 405, _),
    assertion(sub_string(R2, _, _, _, "Allow: POST")),
    raw_exchange("DELETE /health HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n", R3),
    reply_body(R3, 405, J3),
    assertion(J3.error == "method_not_allowed"),
    assertion(sub_string(R3, _, _, _, "Allow: GET, HEAD")).

test(perceive_a_real_cloud) :-
    root_dir(Root),
    directory_file_path(Root, 'data/pcl/office1.pcd', Cloud),
    retractall(user:perceived(_, _)),
    request(post, '/perceive?format=pcd&map_from_base=1,0,0,2.5,0,1,0,0,0,0,1,0,0,0,0,1',
            file(Cloud), 200, J),
    assertion(J.perceived == true),
    user:perceived(N, Pose),
    assertion(N == 254456),            % the frame's valid points: the upload arrived whole
    assertion(Pose == [1, 0, 0, 2.5, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]),
    request(get, '/map', none, 200, M),
    assertion(M =@= _{furniture: [_{valid_points: 254456}]}).

test(perceive_bad_requests) :-
    root_dir(Root),
    directory_file_path(Root, 'data/pcl/office1.pcd', Cloud),
    request(post, '/perceive', file(Cloud), 400, J1),                     % no format
    assertion(sub_string(J1.message, _, _, _, "format")),
    request(post, '/perceive?format=pcd&map_from_base=1,2,3', file(Cloud), 400, J0),
    assertion(J0.message == "map_from_base has 3 values, not 16 comma-separated numbers (row-major 4x4)"),
    request(post, '/perceive?format=pcd&map_from_base=1,0,0,nan,0,1,0,0,0,0,1,0,0,0,0,1', file(Cloud), 400, J4),
    assertion(J4.message == "map_from_base value 4 ('nan') is not a finite number"),
    request(post, '/perceive?format=pcd&map_from_base=1,0,0,1e400,0,1,0,0,0,0,1,0,0,0,0,1', file(Cloud), 400, J5),
    assertion(J5.message == "map_from_base value 4 ('1e400') is not a finite number"),
    request(post, '/perceive?format=pcd&format=ply', file(Cloud), 400, J6),  % which one counts?
    assertion(J6.message == "parameter format is given twice"),
    request(post, '/perceive?format=pcd&pose=1,2,0', file(Cloud), 400, J2),   % was ignored
    assertion(sub_string(J2.message, _, _, _, "unknown parameter pose")),
    request(post, '/perceive?format=pcd', "not a cloud", Status, J3),     % corrupt file
    assertion(Status == 400),
    % the core's message, the upload named as such (not the server's temp file, and not in
    % SWI-Prolog's doubled quotes: found `'the upload'')
    assertion(J3.message == "the upload: not a PCD file (header line 1: 'not a cloud')"),
    assertion(\+ sub_string(J3.message, _, _, _, "/tmp")).

% The cloud options of domus_load_cloud/3 and domus_scene/3 as query parameters (a TUM depth PNG
% was read in millimetres, 5 times too deep, without a word): handed to the hook perceive/3;
% their values are checked where they are used, with those checks' messages.
test(perceive_with_cloud_options) :-
    root_dir(Root),
    directory_file_path(Root, 'data/open3d/icl_livingroom_depth_00000.png', Png),
    retractall(user:perceived_with(_, _)),
    request(post, '/perceive?format=png&depth_encoding=TUM&fx=525&max_depth=2&camera_height=1.2&pitch=20',
            file(Png), St, J0),
    assertion(St-J0.get(perceived) == 200-true),
    user:perceived_with(N, Options),
    assertion(Options == [load([depth_encoding(tum), fx(525), max_depth(2)]), scene([camera_height(1.2), pitch(20)])]),
    domus_load_cloud(Png, C, [depth_encoding(tum), max_depth(2)]),
    domus_cloud_property(C, valid_points(N0)),
    assertion(N == N0),
    request(post, '/perceive?format=png&fx=0', file(Png), 400, J1),
    assertion(J1.message == "depth image parameter fx must be a focal length in [1, 1e6] [pixels], got 0"),
    request(post, '/perceive?format=png&fx=wide', file(Png), 400, J2),
    assertion(J2.message == "fx=wide is not a finite number"),
    % decimal numbers only, not Prolog's syntax ("1 2" was 12, 0x10 16, 0'a 97)
    forall(member(Bad, ['1%202', '0x10', '0%27a', '1_000']),
           ( atom_concat('/perceive?format=png&fx=', Bad, BadPath),
             request(post, BadPath, file(Png), 400, _) )),
    retractall(user:perceived_with(_, _)),
    request(post, '/perceive?format=png&fx=%2B525.&cy=2.395e2', file(Png), 200, _),
    user:perceived_with(_, [load(GoodLoad)|_]),
    assertion(GoodLoad =@= [fx(525.0), cy(239.5)]),
    length(Zeros, 400), maplist(=(0'0), Zeros), atom_codes(Big, [0'1|Zeros]),   % no float holds it
    atom_concat('/perceive?format=png&fx=', Big, BigPath),
    request(post, BigPath, file(Png), 400, J2b),
    assertion(sub_string(J2b.message, _, _, _, "is not a finite number")),
    request(post, '/perceive?format=png&depth_encoding=kinect', file(Png), 400, J3),
    assertion(J3.message == "option depth_encoding needs one of tum, mm, millimetres, millimeters, sun, scale, not kinect").

test(oversized_upload) :-
    root_dir(Root),
    directory_file_path(Root, 'data/pcl/region_growing_rgb_tutorial.pcd', Big),  % 2.3 MB
    size_file(Big, Size),
    assertion(Size < 3000000),
    tmp_file_stream(File, Out, [extension(pcd), encoding(binary)]),
    setup_call_cleanup(open(Big, read, In, [type(binary)]),
                       ( copy_stream_data(In, Out), seek(In, 0, bof, _), copy_stream_data(In, Out) ),
                       ( close(In), close(Out) )),
    request(post, '/perceive?format=pcd', file(File), Status, J),
    delete_file(File),
    assertion(Status == 413),
    assertion(J.error == "too_large").

% 8 clients at once, 25 requests each, every answer checked: nothing lost, no error.
test(eight_clients_in_parallel) :-
    numlist(1, 8, Clients),
    maplist([C, Id]>>thread_create(client(C), Id, []), Clients, Ids),
    maplist([Id, R]>>thread_join(Id, R), Ids, Results),
    assertion(maplist(==(true), Results)).

client(C) :-
    forall(between(1, 25, I),
           ( N is C * 1000 + I,
             format(string(Q), "test_square(~w, S)", [N]),
             ask(Q, 200, J),
             Expected is N * N,
             (   J.solutions =@= [_{'S': Expected}]
             ->  true
             ;   throw(wrong_answer(N, J))
             ) )).

:- end_tests(domus_serve).

% The `domus serve` command: a separate process serving the knowledge base (world map, queries,
% their whitelist), bound to 127.0.0.1; a map journal given with --map keeps what was perceived.
:- begin_tests(domus_serve_command, [condition(getenv('DOMUS_CLI', _))]).

with_command(Args, Goal) :-
    getenv('DOMUS_CLI', Cli),
    process_create(Cli, [serve, '--port', 0|Args], [stdout(pipe(Out)), process(Pid)]),
    call_cleanup(( read_line_to_string(Out, Line),
                   (   sub_string(Line, B, 10, _, "127.0.0.1:"),
                       B2 is B + 10,
                       sub_string(Line, B2, _, 0, Rest),
                       split_string(Rest, "/", "", [PortS|_]),
                       number_string(Port, PortS)
                   ->  call(Goal, Port)
                   ;   throw(unexpected_first_line(Line))
                   ) ),
                 ( process_kill(Pid), process_wait(Pid, _), close(Out) )).

office_frame(File) :-
    root_dir(Root),
    directory_file_path(Root, 'data/pcl/office1.pcd', File).

% A map journal of this process (ctest -j runs suites at once).
scratch_map(File) :-
    root_dir(Root),
    current_prolog_flag(pid, Pid),
    format(atom(Dir), "~w/build/test-serve/~w", [Root, Pid]),
    make_directory_path(Dir),
    format(atom(File), "~w/office.map", [Dir]),
    (   exists_file(File) -> delete_file(File) ; true ).

test(command) :-
    scratch_map(Map),
    with_command(['--map', Map], command_checks),
    % A new service on the same journal knows the office without perceiving it again.
    with_command(['--map', Map], command_checks_again),
    file_directory_name(Map, Dir),
    delete_directory_and_contents(Dir).

command_checks(Port) :-
    request(Port, get, '/health', none, 200, H),
    assertion(H.status == "ok"),
    assertion(memberchk("place_for/3", H.questions)),
    request(Port, get, '/map', none, 200, M0),
    assertion(M0.instances == []),
    request(Port, post, '/ask', "{\"query\": \"place_for(glass, S, P)\"}", 200, A0),
    assertion(A0.solutions == []),
    request(Port, post, '/ask', "{\"query\": \"shell('ls')\"}", 403, F),
    assertion(F.error == "forbidden"),
    request(Port, post, '/ask', "{\"query\": \"halt\"}", 403, _),
    office_frame(Frame),
    request(Port, post, '/perceive?format=pcd', file(Frame), 200, P),
    assertion(P.perceived == true),
    glass_on_table(Port).

command_checks_again(Port) :-
    glass_on_table(Port).

% The office frame: the glass goes on the dining table first, its top 0.75-0.85 m high.
glass_on_table(Port) :-
    request(Port, post, '/ask', "{\"query\": \"place_for(glass, S, P)\"}", 200, A),
    A.solutions = [First|_],
    assertion(First.'S' == "dining_table_1"),
    First.'P' = [_, _, Z],
    assertion((Z > 0.75, Z < 0.85)),
    request(Port, get, '/map', none, 200, M),
    findall(C, ( member(I, M.instances), C = I.class ), Classes),
    assertion(memberchk("dining_table", Classes)),
    assertion(memberchk("chair", Classes)).

:- end_tests(domus_serve_command).
