:- module(domus_serve,
          [ domus_serve/1,              % +Options
            domus_serve_stop/1,         % +Port
            domus_serve_answer/3,       % +QueryText, -Status, -Reply
            domus_serve_question/1,     % ?Head
            domus_serve_json/2          % +Term, -JSON
          ]).
:- use_module(library(http/thread_httpd)).
:- use_module(library(socket), [tcp_setopt/2, tcp_open_socket/3]).
:- use_module(library(http/http_dispatch)).
:- use_module(library(http/json)).
:- use_module(library(time)).
:- use_module(library(error)).
:- use_module(library(option)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(utf8)).
:- use_module(library(domus)).

/** <module> Domus JSON service: the knowledge base over HTTP

A small HTTP server (SWI-Prolog's library(http/thread_httpd)) through which a
robot asks the knowledge base.  It answers only *questions*: goals that are
instances of a head declared with the hook question/1.  Start it with
domus_serve/1 or the command `domus serve [--port P] [--host H] [--map FILE]`.

Endpoints (every reply is JSON, errors as `{"error": Kind, "message": Text}`
with an HTTP status code):

  - `POST /ask` with body `{"query": "place_for(glass, S, P)"}`: all
    solutions (at most max_solutions) as `{"solutions": [{"S": "h0", "P":
    [x, y, z]}, ...]}`, the form of `domus ask --json`: one key per variable
    (variables starting with `_` are left out), numbers as numbers, atoms
    and strings as strings, point(X,Y,Z) as `[x, y, z]`, lists as arrays,
    other compounds as `{"name": N, "args": [...]}`, unbound variables as
    null (see domus_serve_json/2).  When more solutions exist than
    max_solutions, `"truncated": true` is added.  Errors: 400 malformed JSON,
    a body without a string `query`, a syntax error in the query or a query
    whose arguments the question rejects (instantiation, type or domain
    error); 403 a goal that is not a question (`"error": "forbidden"`); 411 no
    Content-Length; 413 a body over max_body bytes; 501 a question whose
    predicate is not loaded; 504 a query running longer than time_limit
    seconds (`"error": "time_limit"`); 500 any other error.
  - `GET /health`: `{"status": "ok", "version": V, "questions": ["p/3", ...]}`.
  - `GET /map`: the world map as map_json/1 gives it (default `{}`).
  - `POST /perceive?format=pcd&map_from_base=r11,r12,...,r44`: the body is a
    cloud file (format `pcd`, `ply` or `png`; at most max_upload bytes), the
    optional map_from_base the robot's pose as 16 comma-separated numbers,
    row-major (p_map = T * p_base; default identity).  The file is handed to
    the hook perceive/2; 501 when no loaded file defines it.  Answers
    `{"perceived": true}`.  Optional cloud options, as domus_load_cloud/3's
    and domus_scene/3's: `depth_encoding`, `depth_scale`, `max_depth`,
    `fx`, `fy`, `cx`, `cy` (how a depth PNG is read), `frame`,
    `camera_height`, `pitch` (how the cloud is levelled) and the core's
    parameters by their Prolog names (`cell`, ...: domus_default_options/2);
    given any, the
    file goes to the hook perceive/3 instead, with [load(LoadOptions),
    scene(SceneOptions)].

Anything else is 404 (unknown path) or 405 (wrong method; HEAD is answered
for the GET paths).  Every error is JSON, `{"error": Kind, "message": Text}`,
also those the HTTP layer gives before any handler runs (400 `bad_request`
for a request line or header that is not HTTP).

## Hooks (multifile, filled by the knowledge-base modules)

  - question(?Head): Head is a question the service may answer. Questions are
    called in this module, which sees library(domus) and, as every module,
    the predicates of module `user` (where the knowledge base's modules are
    loaded).  A query is
    accepted when Head subsumes it (question(place_for(_, _, _)) accepts
    every place_for/3 goal; question(place_for(glass, _, _)) only glasses).
    This module itself declares domus_default_options/2 and
    domus_live_clouds/1.
  - map_json(-JSON): the world map as a JSON term (a dict or json([...])).
  - perceive(+File, +MapFromBase): perceive a cloud file; MapFromBase is a
    list of 16 numbers or the atom `identity`.  Calls are serialised.
  - perceive(+File, +MapFromBase, +Options): the same with the cloud
    options of the request, [load(LoadOptions), scene(SceneOptions)].
  - domus_embed:load_map(+File): used for the option map(File) (as by the C++
    embedding's Options::map_file).
*/

:- multifile question/1, map_json/1, perceive/2, perceive/3, domus_embed:load_map/1.
:- dynamic question/1, domus_embed:load_map/1.   % question/1 may also be asserted at run time

question(domus_default_options(_, _)).
question(domus_live_clouds(_)).

:- dynamic setting_/2.            % setting_(Name, Value) of the running server

%!  domus_serve_question(?Head) is nondet.
%
%   Head is a question the service answers (the hook question/1).

domus_serve_question(Head) :-
    question(Head).

%!  domus_serve(+Options) is det.
%
%   Starts the service in background threads and returns.  Options:
%
%     - port(?Port): TCP port; 0 or unbound: a free one (Port is then
%       unified with it).  Default 8080.
%     - host(+Host): the address to bind to.  Default '127.0.0.1' (only this
%       machine); '0.0.0.0' for every interface.
%     - map(+File): load this world map first (hook domus_embed:load_map/1).
%     - workers(+N): threads answering requests at once, 1..256.  Default 8.
%     - time_limit(+S): longest run of one query [s], > 0.  Default 5.
%     - perceive_time_limit(+S): longest run of one perceive [s], > 0.
%       Default 120.
%     - max_solutions(+N): at most N solutions per answer, >= 1.  Default 100.
%     - max_body(+Bytes): largest /ask body [bytes], >= 16.  Default 65536.
%     - max_upload(+Bytes): largest /perceive body [bytes], >= 16.  Default
%       67108864 (64 MiB).
%
%   One service per process: the settings are global.
%
%   @error domain_error(domus_serve_option, Opt) for an unknown option.

domus_serve(Options) :-
    must_be(list, Options),
    maplist(check_option, Options),
    option(port(Port0), Options, 8080),
    option(host(Host), Options, '127.0.0.1'),
    option(workers(Workers), Options, 8),
    (   var(Port0) -> true ; Port0 =:= 0 -> true ; Port = Port0 ),
    % the settings before, put back when the service cannot start (a port in use, a bad map)
    findall(N-V, setting_(N, V), Before),
    catch(( forall(member(N-D, [time_limit-5, perceive_time_limit-120, max_solutions-100,
                                max_body-65536, max_upload-67108864]),
                   ( Opt =.. [N, V], option(Opt, Options, D),
                     retractall(setting_(N, _)), assertz(setting_(N, V)) )),
            (   option(map(File), Options)
            ->  load_map(File)
            ;   true
            ),
            % timeout: a connection that sends nothing for that long is closed (one that stops
    % mid-body after a 408, body_read/1), so that as many idle connections as workers cannot
    % hold the service (60 s by default)
    % with SIGPIPE blocked while the server's threads are made, so that they inherit it: a
    % client resetting its connection ended the process (see '$domus_block_sigpipe'/1)
    setup_call_cleanup(domus:'$domus_block_sigpipe'(Blocked),
                       http_server(http_dispatch, [port(Host:Port), workers(Workers), timeout(10)]),
                       domus:'$domus_restore_sigpipe'(Blocked)),
            assertz(serving_port(Port)) ),
          E,
          ( retractall(setting_(_, _)),
            forall(member(N-V, Before), assertz(setting_(N, V))),
            throw(E) )),
    (   var(Port0) -> Port0 = Port ; true ),
    print_message(informational, domus_serve(listening(Host, Port))).

% The HTTP layer answers some requests itself, before any handler runs: a request line or a
% header that is not HTTP (400), an error escaping a handler (500), no worker free (503). On
% the workers of a domus service those replies are JSON as well, {"error": Kind, "message":
% Text} like the handlers' errors, not SWI-Prolog's HTML pages. Other HTTP servers of the
% process keep their pages: the worker's thread alias (httpd@Host:Port_N) names the port.
:- multifile http:status_reply/3.
http:status_reply(Term, body(application/json, utf8, Content), _Options) :-
    domus_worker,
    layer_error(Term, Kind, Message),
    with_output_to(string(Content),
                   ( json_write(current_output, json([error=Kind, message=Message]), [width(0)]),
                     nl )).

:- dynamic serving_port/1.      % serving_port(Port): a service started by domus_serve/1

% A client that resets its connection or goes away before the reply is written is no error of
% the service: SWI-Prolog's HTTP layer printed "ERROR: ... Socket error: Connection reset by
% peer" for each one. On the workers of a domus service these messages are not printed.
:- multifile user:message_hook/3.
user:message_hook(error(E, _), error, _) :-
    client_gone(E),
    domus_worker.

client_gone(socket_error(Code, _)) :- memberchk(Code, [econnreset, epipe, econnaborted]).
client_gone(io_error(write, _)).        % the reply's write to the closed socket (EPIPE)

domus_worker :-
    thread_self(Me),
    thread_property(Me, alias(Alias)),              % httpd@Host:Port_N or httpd@Port_N
    atom_concat('httpd@', Rest, Alias),
    atomic_list_concat(Parts, '_', Rest),
    append(Front, [_Worker], Parts),
    atomic_list_concat(Front, '_', Address),
    atomic_list_concat(HostPort, ':', Address),
    last(HostPort, PortText),
    atom_number(PortText, Port),
    serving_port(Port),
    !.

layer_error(bad_request(E), bad_request, Msg) :- message_text(E, Msg).
layer_error(server_error(E), server_error, Msg) :- message_text(E, Msg).
layer_error(service_unavailable(Why), service_unavailable, Msg) :-
    (   Why == busy
    ->  Msg = "the service is out of resources, try again later"
    ;   message_text(Why, Msg)
    ).
layer_error(not_found(URL), not_found, Msg) :-
    format(string(Msg), "no such path: ~w", [URL]).
layer_error(method_not_allowed(Method, URL), method_not_allowed, Msg) :-
    upcase_atom(Method, Up),
    format(string(Msg), "~w does not support ~w", [URL, Up]).

% Answers are written in one go after the query: without TCP_NODELAY on the server's side a
% reply longer than the socket stream's buffer (a place_for/3 answer of 100 solutions, ~8 kB)
% leaves its tail waiting for the client's delayed ACK (~40 ms on Linux) on a kept-alive
% connection.  So every connection accepted by a thread_httpd server in this process gets
% nodelay (which only sends sooner).
:- multifile thread_httpd:open_client_hook/6.
thread_httpd:open_client_hook(tcp_client(Socket, Goal, Peer), Goal, In, Out,
                              [peer(Peer), protocol(http)], _Options) :-
    tcp_setopt(Socket, nodelay),
    tcp_open_socket(Socket, In, Out).

check_option(Opt) :-
    (   var(Opt)
    ->  instantiation_error(Opt)
    ;   option_type(Opt, Type)
    ->  arg(1, Opt, V),
        (   Type == port
        ->  (var(V) -> true ; integer_in(V, 0, 65535))
        ;   Type == positive_number
        ->  must_be(number, V),
            (   V > 0 -> true ; domain_error(positive_number, V) )
        ;   Type = between(L, H)
        ->  integer_in(V, L, H)
        ;   Type == positive_integer
        ->  integer_in(V, 1, inf)
        ;   must_be(Type, V)
        )
    ;   domain_error(domus_serve_option, Opt)
    ).

% integer_in(+V, +L, +H): V is an integer in [L, H]: a type_error for a non-integer, a
% domain_error for one out of range (must_be/2 gives a type_error for both).
integer_in(V, L, H) :-
    must_be(integer, V),
    (   V >= L, ( H == inf -> true ; V =< H )
    ->  true
    ;   domain_error(between(L, H), V)
    ).

option_type(port(_), port).
option_type(host(_), atomic).
option_type(map(_), text).
option_type(workers(_), between(1, 256)).
option_type(time_limit(_), positive_number).
option_type(perceive_time_limit(_), positive_number).
option_type(max_solutions(_), positive_integer).
option_type(max_body(_), between(16, inf)).
option_type(max_upload(_), between(16, inf)).

% hook_defined(+Head): some loaded file gave the hook Head (of this module) a clause.
hook_defined(Head) :-
    predicate_property(Head, number_of_clauses(N)),
    N > 0.

load_map(File) :-
    (   predicate_property(domus_embed:load_map(_), number_of_clauses(N)), N > 0
    ->  (   domus_embed:load_map(File)
        ->  true
        ;   domain_error(domus_map_file, File)
        )
    ;   format(string(Msg), "no loader for the map ~w: no loaded file defines the \c
                             hook domus_embed:load_map/1", [File]),
        throw(error(existence_error(domus_embed_hook, domus_embed:load_map/1),
                    context(domus_serve/1, Msg)))
    ).

setting(Name, Value) :-
    (   setting_(Name, V0) -> Value = V0 ; default_setting(Name, Value) ).

default_setting(time_limit, 5).
default_setting(perceive_time_limit, 120).
default_setting(max_solutions, 100).
default_setting(max_body, 65536).
default_setting(max_upload, 67108864).

%!  domus_serve_stop(+Port) is det.
%
%   Stops the service started on Port.

domus_serve_stop(Port) :-
    http_stop_server(Port, []),
    retractall(serving_port(Port)).

:- multifile prolog:message//1.
prolog:message(domus_serve(listening(Host, Port))) -->
    [ 'domus serve: listening on http://~w:~w/'-[Host, Port] ].

                 /*******************************
                 *           HANDLERS           *
                 *******************************/

:- http_handler(root(ask), ask_handler, []).
:- http_handler(root(health), health_handler, []).
:- http_handler(root(map), map_handler, []).
:- http_handler(root(perceive), perceive_handler, []).
:- http_handler(root(.), not_found_handler, [prefix, priority(-100)]).

% reply(+Status, +JSON): a JSON reply with an HTTP status (CGI Status header).
reply(Status, JSON) :-
    reply(Status, JSON, []).
reply(Status, JSON, Headers) :-
    format("Status: ~d~n", [Status]),
    forall(member(H, Headers), format("~w~n", [H])),
    format("Content-type: application/json; charset=UTF-8~n~n"),
    json_write(current_output, JSON, [width(0)]),
    nl.

error_reply(Status, Kind, Message) :-
    error_reply(Status, Kind, Message, []).
error_reply(Status, Kind, Message, Headers) :-
    reply(Status, json([error=Kind, message=Message]), Headers).

% A handled request: replies with the JSON error of a http_error(Status, Kind, Msg[, Headers]).
% Error replies close the connection: the request's body may be unread.
handled(Goal) :-
    catch(Goal, http_error(Status, Kind, Msg, Headers),
          error_reply(Status, Kind, Msg, ['Connection: close'|Headers])).

http_error(Status, Kind, Msg) :-
    throw(http_error(Status, Kind, Msg, [])).

method(Request, Method) :-
    memberchk(method(M), Request),
    (   M == Method
    ->  true
    ;   M == head, Method == get        % the GET reply's headers; the HTTP layer drops the body
    ->  true
    ;   upcase_atom(Method, Up),
        format(string(Msg), "use ~w for this path", [Up]),
        (   Method == get
        ->  Allow = "Allow: GET, HEAD"
        ;   format(string(Allow), "Allow: ~w", [Up])
        ),
        throw(http_error(405, method_not_allowed, Msg, [Allow]))
    ).

not_found_handler(Request) :-
    memberchk(path(Path), Request),
    format(string(Msg), "no such path: ~w (paths: POST /ask, POST /perceive, GET /map, GET /health)",
           [Path]),
    error_reply(404, not_found, Msg).

health_handler(Request) :-
    handled(( method(Request, get),
              findall(S, ( question(H), functor(H, N, A), format(string(S), "~w/~w", [N, A]) ), Qs0),
              sort(Qs0, Qs),
              reply(200, json([status=ok, version="0.1.0", questions=Qs])) )).

map_handler(Request) :-
    handled(( method(Request, get),
              (   hook_defined(map_json(_)), map_json(JSON)
              ->  true
              ;   JSON = json([])
              ),
              reply(200, JSON) )).

% read_body(+Request, +MaxBytes, -Bytes): the body as a string of bytes (codes 0..255).
body_length(Request, Max, Len) :-
    (   memberchk(content_length(Len), Request)
    ->  true
    ;   http_error(411, length_required, "the request needs a Content-Length header")
    ),
    (   integer(Len), Len >= 0
    ->  true
    ;   http_error(400, bad_request, "the Content-Length header must be a byte count >= 0")
    ),
    (   Len > Max
    ->  format(string(Msg), "the body has ~D bytes; at most ~D are accepted", [Len, Max]),
        % A client that sends all before reading gets the reply if the body is not huge;
        % the connection is closed after it (error replies always are).
        % (A client waiting for 100 Continue has sent nothing: the reply goes at once.)
        (   Len =< 8 * 1048576, \+ expects_continue(Request), memberchk(input(In), Request)
        ->  catch(( set_stream(In, encoding(octet)),
                    setup_call_cleanup(open_null_stream(Null), copy_stream_data(In, Null, Len),
                                       close(Null)) ),
                  _, true)
        ;   true
        ),
        http_error(413, too_large, Msg)
    ;   continue_if_expected(Request)
    ).

% continue_if_expected(+Request): a client that waits to be told to send its body (Expect:
% 100-continue, which curl sends for bodies over 1 MB) is told so once its length is accepted.
% SWI-Prolog's HTTP layer does not answer it, so every upload waited curl's full second first.
continue_if_expected(Request) :-
    (   expects_continue(Request),
        memberchk(pool(client(_, _, _, Out)), Request)
    ->  catch(( format(Out, "HTTP/1.1 100 Continue\r\n\r\n", []), flush_output(Out) ), _, true)
    ;   true
    ).

% body_read(:Goal): Goal reads the request's body; a client that stops sending it for the
% connection's timeout (10 s) gets 408, not a 500 naming the socket's stream.
body_read(Goal) :-
    catch(Goal, error(timeout_error(read, _), _),
          http_error(408, request_timeout,
                     "the request's body stopped coming: nothing arrived for 10 s before its Content-Length was reached")).

expects_continue(Request) :-
    memberchk(expect(E), Request),
    atom(E),
    downcase_atom(E, '100-continue').

read_body(Request, Max, Text) :-
    body_length(Request, Max, Len),
    memberchk(input(In), Request),
    set_stream(In, encoding(octet)),
    body_read(read_string(In, Len, Bytes)),
    string_codes(Bytes, ByteCodes),
    (   phrase(utf8_codes(Codes), ByteCodes)
    ->  string_codes(Text, Codes)
    ;   http_error(400, bad_request, "the body is not UTF-8")
    ).

ask_handler(Request) :-
    handled(( method(Request, post),
              setting(max_body, Max),
              read_body(Request, Max, Text),
              query_text(Text, Query),
              domus_serve_answer(Query, Status, Reply),
              reply(Status, Reply) )).

query_text(Text, Query) :-
    (   catch(setup_call_cleanup(open_string(Text, In),
                                 ( json_read(In, JSON, [value_string_as(string)]),
                                   json_end(In) ),
                                 close(In)),
              _, fail)
    ->  true
    ;   http_error(400, malformed_json, "the body is not valid JSON")
    ),
    (   JSON = json(Pairs), memberchk(query=Q, Pairs), ( string(Q) ; atom(Q) )
    ->  atom_string(Q, Query0)
    ;   http_error(400, bad_request, "the body must be a JSON object with a string \"query\"")
    ),
    string_codes(Query0, Codes0),
    (   utf16_pairs(Codes0, Codes)
    ->  string_codes(Query, Codes)
    ;   http_error(400, bad_request, "the query holds a lone UTF-16 surrogate (\\ud800-\\udfff): not Unicode text")
    ).

% utf16_pairs(+Codes0, -Codes): JSON's escaped surrogate pairs ("\ud83d\ude00", which the JSON
% reader keeps as two code points) joined into their character; fails on a lone surrogate.
utf16_pairs([], []).
utf16_pairs([H, L|T0], [C|T]) :-
    H >= 0xD800, H =< 0xDBFF, L >= 0xDC00, L =< 0xDFFF,
    !,
    C is 0x10000 + ((H - 0xD800) << 10) + (L - 0xDC00),
    utf16_pairs(T0, T).
utf16_pairs([C|T0], [C|T]) :-
    \+ ( C >= 0xD800, C =< 0xDFFF ),
    utf16_pairs(T0, T).

% Nothing but white space after the JSON value.
% bracket_depth(+Text, -Depth): the deepest nesting of (, [ and { in Text, quotes not told
% apart (an upper bound). The parser recurses on the C stack per level: a 15,000-deep term
% overflowed an HTTP worker's stack and took the whole server down, so deep text is refused
% before it is parsed.
bracket_depth(Text, Depth) :-
    string_codes(Text, Codes),
    foldl(bracket_step, Codes, 0-0, _-Depth).

bracket_step(C, D0-M0, D-M) :-
    (   memberchk(C, `([{`) -> D is D0 + 1
    ;   memberchk(C, `)]}`) -> D is max(0, D0 - 1)
    ;   D = D0
    ),
    M is max(M0, D).

json_end(In) :-
    read_string(In, _, Rest),
    split_string(Rest, "", " \t\r\n", [""]).

%!  domus_serve_answer(+QueryText, -Status, -Reply) is det.
%
%   The answer of `POST /ask` to the query QueryText (a string): Status is
%   the HTTP status code and Reply the JSON term (json([...])) sent back.

domus_serve_answer(Text, Status, Reply) :-
    must_be(text, Text),
    % fresh variables: answer/3 binds its status to 200 in its head, before it can throw
    catch(answer(Text, S0, R0), http_error(S1, Kind, Msg, _),
          ( S0 = S1, R0 = json([error=Kind, message=Msg]) )),
    Status = S0,
    Reply = R0.

answer(Text, 200, json(Pairs)) :-
    bracket_depth(Text, Depth),
    (   Depth > 1000
    ->  format(string(TooDeep), "the query nests brackets ~d deep (at most 1000)", [Depth]),
        http_error(400, bad_request, TooDeep)
    ;   true
    ),
    (   catch(domus:query_term(Text, Goal, Bindings), E, true)
    ->  true
    ;   E = error(syntax_error(end_of_file), _)
    ),
    (   nonvar(E)
    ->  message_text(E, Msg), http_error(400, syntax_error, Msg)
    ;   Goal == end_of_file
    ->  http_error(400, bad_request, "the query is empty")
    ;   var(Goal)
    ->  http_error(403, forbidden, "a variable is not a question")
    ;   \+ callable(Goal)
    ->  format(string(Msg), "~q is not a goal", [Goal]),
        http_error(400, bad_request, Msg)
    ;   \+ ( question(Head), subsumes_term(Head, Goal) )
    ->  functor(Goal, N, A),
        findall(S, ( question(H), functor(H, HN, HA), format(string(S), "~w/~w", [HN, HA]) ), Qs0),
        sort(Qs0, Qs),
        atomic_list_concat(Qs, ', ', QText),
        format(string(Msg), "~w/~w is not a question of the knowledge base (questions: ~w)",
               [N, A, QText]),
        http_error(403, forbidden, Msg)
    ;   true
    ),
    exclude(hidden_binding, Bindings, Shown),
    maplist(binding_name_var, Shown, Names, Vars),
    Template =.. [v|Vars],
    setting(time_limit, Limit),
    setting(max_solutions, Max),
    Max1 is Max + 1,
    catch(call_with_time_limit(Limit, findall(Template, limit(Max1, domus_serve:Goal), Sols0)),
          E2, goal_error(E2, Limit)),
    length(Sols0, Count),
    (   Count > Max
    ->  length(Sols, Max), append(Sols, _, Sols0), Truncated = [truncated= @(true)]
    ;   Sols = Sols0, Truncated = []
    ),
    maplist(solution_json(Names), Sols, JSONs),
    append([solutions=JSONs], Truncated, Pairs).

hidden_binding(Name=_) :-
    sub_atom(Name, 0, _, _, '_').

binding_name_var(Name=Var, Name, Var).

solution_json(Names, Template, json(Pairs)) :-
    Template =.. [v|Values],
    maplist(name_value_json, Names, Values, Pairs).

name_value_json(Name, Value, Name=JSON) :-
    domus_serve_json(Value, JSON).

goal_error(http_error(S, K, M, H), _) :-
    !,
    throw(http_error(S, K, M, H)).
goal_error(time_limit_exceeded, Limit) :-
    !,
    format(string(Msg), "the query ran longer than the time limit of ~w s", [Limit]),
    http_error(504, time_limit, Msg).
goal_error(error(existence_error(procedure, PI), _), _) :-
    !,
    format(string(Msg), "the question ~q is not loaded in this knowledge base", [PI]),
    http_error(501, not_implemented, Msg).
goal_error(E, _) :-
    message_text(E, Msg),
    (   E = error(Formal, _), client_error(Formal)
    ->  http_error(400, bad_request, Msg)
    ;   E = error(resource_error(_), _)
    ->  http_error(503, resource_error, Msg)
    ;   http_error(500, internal_error, Msg)
    ).

client_error(instantiation_error).
client_error(type_error(_, _)).
client_error(domain_error(_, _)).
client_error(existence_error(_, _)).
client_error(uninstantiation_error(_)).
client_error(representation_error(_)).

message_text(E, Msg) :-
    (   catch('$messages':translate_message(E, Lines, []), _, fail),
        catch(with_output_to(string(S), print_message_lines(current_output, '', Lines)), _, fail)
    ->  split_string(S, "", "\n ", [Msg])
    ;   format(string(Msg), "~q", [E])
    ).

%!  domus_serve_json(+Term, -JSON) is det.
%
%   JSON (a term for json_write/3) of an answer value: numbers as numbers
%   (NaN and infinities as null), atoms and strings as strings,
%   point(X,Y,Z) with numbers as `[X, Y, Z]`, proper lists as arrays, other
%   compounds as `{"name": Name, "args": [...]}`, unbound variables as null,
%   anything else (blobs such as clouds, dicts) as its written form.

domus_serve_json(V, J) :-
    (   cyclic_term(V)                              % as the C++ to_json; it would never end
    ->  J = "<cyclic term>"
    ;   value_json(0, V, J)
    ).

% value_json(+Depth, +V, -J): V at nesting Depth.  Deeper than 1000 levels a value is the
% string "<term nested more than 1000 deep>", as in the C++ API's answers: a 100,000-deep
% answer took a worker a minute (its cyclic test ran again at every level), past the time
% limit, which covers the query, not its reply.
value_json(D, V, J) :-
    (   var(V) -> J = @(null)                       % json_write/3's JSON null (an atom null is "null")
    ;   D > 1000 -> J = "<term nested more than 1000 deep>"
    ;   integer(V) -> J = V
    ;   float(V) -> ( V =:= V, abs(V) =\= inf -> J = V ; J = @(null) )
    ;   number(V) -> J is float(V)
    ;   atom(V) -> atom_string(V, J)
    ;   string(V) -> J = V
    ;   V = point(X, Y, Z), number(X), number(Y), number(Z) -> maplist(value_json(D), [X, Y, Z], J)
    ;   is_list(V) -> D1 is D + 1, maplist(value_json(D1), V, J)
    ;   compound(V), \+ is_dict(V)
    ->  compound_name_arguments(V, Name, Args),
        atom_string(Name, NameS),
        D1 is D + 1,
        maplist(value_json(D1), Args, JArgs),
        J = json([name=NameS, args=JArgs])
    ;   format(string(J), "~q", [V])
    ).

                 /*******************************
                 *           PERCEIVE           *
                 *******************************/

% The upload is read (at most max_upload bytes) before the request is checked, so that a
% client sending all of it before reading gets the error reply rather than a broken pipe.
perceive_handler(Request) :-
    handled(( method(Request, post),
              setting(max_upload, Max),
              body_length(Request, Max, Len),
              (   memberchk(search(Search), Request) -> true ; Search = [] ),
              (   catch(cloud_format(Search, Ext0), E0, true) -> true ; true ),
              (   var(E0) -> Ext = Ext0 ; Ext = bin ),
              memberchk(input(In), Request),
              setup_call_cleanup(
                  tmp_file_stream(File, Out, [extension(Ext), encoding(binary)]),
                  ( set_stream(In, encoding(octet)),
                    body_read(copy_stream_data(In, Out, Len)),
                    close(Out),
                    (   nonvar(E0) -> throw(E0) ; true ),
                    perceive_file(Search, File)
                  ),
                  ( catch(close(Out, [force(true)]), _, true), catch(delete_file(File), _, true) )),
              reply(200, json([perceived= @(true)])) )).

perceive_file(Search, File) :-
    (   hook_defined(perceive(_, _))
    ->  true
    ;   http_error(501, not_implemented,
                   "this knowledge base has no world map: no loaded file defines the hook domus_serve:perceive/2")
    ),
    pose_param(Search, Pose),
    cloud_options(Search, Options),
    (   Options == []
    ->  true
    ;   hook_defined(perceive(_, _, _))
    ->  true
    ;   http_error(501, not_implemented,
                   "this knowledge base takes no cloud options: no loaded file defines the hook domus_serve:perceive/3")
    ),
    setting(perceive_time_limit, Limit),
    catch(call_with_time_limit(Limit, with_mutex(domus_serve_perceive, perceive_once(File, Pose, Options))),
          E, perceive_error(E, File, Limit)).

% perceive_error(+E, +TmpFile, +Limit): as goal_error/2, with the upload named as such (not the
% server's temporary file), and a cloud that could not be levelled (no floor found) a 422: the
% request was sound, the map could not take it.
perceive_error(E, File, Limit) :-
    (   E = error(Formal, Context), Formal \= existence_error(procedure, _)
    ->  % the core's own message when the error carries one ("the upload: not a PCD file ..."),
        % not SWI-Prolog's, which quoted the culprit twice (found `'the upload'')
        (   Context = context(_, Msg1), string(Msg1), Msg1 \== ""
        ->  Msg0 = Msg1
        ;   message_text(E, Msg0)
        ),
        atomic_list_concat(Parts, File, Msg0),
        atomic_list_concat(Parts, 'the upload', MsgA),
        atom_string(MsgA, Msg),
        (   Formal = domain_error(floor, _)
        ->  http_error(422, not_perceived, Msg)
        ;   client_error(Formal)
        ->  http_error(400, bad_request, Msg)
        ;   Formal = resource_error(_)
        ->  http_error(503, resource_error, Msg)
        ;   http_error(500, internal_error, Msg)
        )
    ;   goal_error(E, Limit)
    ).

perceive_once(File, Pose, Options) :-
    (   (   Options == []
        ->  perceive(File, Pose)
        ;   perceive(File, Pose, Options)
        )
    ->  true
    ;   http_error(422, not_perceived, "the world map did not take the cloud (perceive/2 failed)")
    ).

% cloud_param(?Name, ?Kind, ?Type): a cloud option of POST /perceive: an option of
% domus_load_cloud/3 (Kind load: a depth PNG's encoding and intrinsics) or of domus_scene/3
% (Kind scene: frame, camera_height, pitch and the core's parameters, e.g. cell), as
% library(domus) declares them; Type number or atom.  Not transform (16 numbers: use
% map_from_base's form if it is ever needed) nor indices.
cloud_param(Name, Kind, Type) :-
    member(Kind-Spec, [load-load, scene-extract]),
    domus:option_spec(Spec, Name, OType, _, _),
    \+ memberchk(Name, [transform, indices]),
    param_type(OType, Type).

param_type(float, number).
param_type(integer, number).
param_type(bool, atom).
param_type(oneof(_), atom).

% cloud_options(+Search, -Options): [load(L), scene(S)] of the request's cloud parameters, []
% when it has none.  Their ranges are checked where they are used (400 with their message).
cloud_options(Search, Options) :-
    findall(Kind-Opt,
            ( member(K=V, Search), cloud_param(K, Kind, Type),
              param_value(Type, K, V, Value), Opt =.. [K, Value] ),
            Pairs),
    (   Pairs == []
    ->  Options = []
    ;   findall(O, member(load-O, Pairs), L),
        findall(O, member(scene-O, Pairs), S),
        Options = [load(L), scene(S)]
    ).

param_value(atom, _, V, A) :-
    atom_string(A0, V), downcase_atom(A0, A).
param_value(number, K, V, N) :-
    (   text_to_string(V, S), finite_number_string(S)
    ->  decimal_number(S, N)
    ;   text_to_string(V, S0), string_length(S0, L),
        (   L > 40 -> sub_string(S0, 0, 40, _, Cut), string_concat(Cut, "...", Shown) ; Shown = S0 ),
        format(string(Msg), "~w=~w is not a finite number", [K, Shown]),
        http_error(400, bad_request, Msg)
    ).

% decimal_number(+S, -N): the number of a finite_number_string/1 (number_string/2 reads "+5"
% and ".5" as no number: they are given the digits it wants).
decimal_number(S, N) :-
    (   sub_string(S, 0, 1, _, "+") -> sub_string(S, 1, _, 0, S1) ; S1 = S ),
    (   sub_string(S1, 0, 1, _, ".") -> string_concat("0", S1, S2)
    ;   sub_string(S1, 0, 2, _, "-.") -> sub_string(S1, 1, _, 0, T), string_concat("-0", T, S2)
    ;   S2 = S1
    ),
    (   sub_string(S2, B, 1, _, "."), B1 is B + 1, \+ ( sub_string(S2, B1, 1, _, D), sub_string("0123456789", _, 1, _, D) )
    ->  sub_string(S2, 0, B1, _, H), sub_string(S2, B1, _, 0, R), atomics_to_string([H, "0", R], S3)
    ;   S3 = S2
    ),
    number_string(N, S3).

cloud_format(Search, Ext) :-
    % an unknown parameter (pose=... for map_from_base=...) was ignored: the identity pose used
    (   member(K=_, Search), \+ memberchk(K, [format, map_from_base]), \+ cloud_param(K, _, _)
    ->  format(string(MsgK), "unknown parameter ~w (known: format, map_from_base and the options \c
                                of domus_load_cloud/3 and domus_scene/3, such as depth_encoding, fx, \c
                                camera_height, pitch, cell)", [K]),
        http_error(400, bad_request, MsgK)
    ;   select(K=_, Search, Rest), memberchk(K=_, Rest)   % which one counts would be a guess
    ->  format(string(MsgK), "parameter ~w is given twice", [K]),
        http_error(400, bad_request, MsgK)
    ;   true
    ),
    (   memberchk(format=F0, Search)
    ->  downcase_atom(F0, F),
        (   memberchk(F, [pcd, ply, png])
        ->  Ext = F
        ;   format(string(Msg), "format=~w: expected pcd, ply or png", [F0]),
            http_error(400, bad_request, Msg)
        )
    ;   http_error(400, bad_request, "say the cloud's format: /perceive?format=pcd (or ply, png)")
    ).

pose_param(Search, Pose) :-
    (   memberchk(map_from_base=Text, Search)
    ->  split_string(Text, ",", " ", Parts),
        length(Parts, Count),
        (   Count =\= 16
        ->  format(string(Msg), "map_from_base has ~d values, not 16 comma-separated numbers (row-major 4x4)",
                   [Count]),
            http_error(400, bad_request, Msg)
        ;   nth1(I, Parts, P), \+ finite_number_string(P)
        ->  format(string(Msg), "map_from_base value ~d ('~s') is not a finite number", [I, P]),
            http_error(400, bad_request, Msg)
        ;   maplist(decimal_number, Parts, Pose)
        )
    ;   Pose = identity
    ).

% finite_number_string(+S): S is the text of a finite decimal number: an optional sign,
% digits with an optional fraction, an optional exponent, at most 40 characters (not nan, inf,
% 1e400, nor Prolog's own syntax: "1 2" was 12, 0x10 16, 0'a 97; and a megabyte of digits took
% the bignum parser 22 s).
finite_number_string(S) :-
    string_length(S, L), L =< 40,
    string_codes(S, Cs),
    phrase(decimal, Cs),
    catch(( decimal_number(S, N),
            F is float(N),
            F =:= F,
            abs(F) < inf ),
          _, fail).

decimal --> sign, digits(D), fraction(F), { D + F > 0 }, exponent.
sign --> "-", !.
sign --> "+", !.
sign --> [].
digits(N) --> [C], { code_type(C, digit) }, !, digits(N0), { N is N0 + 1 }.
digits(0) --> [].
fraction(N) --> ".", !, digits(N).
fraction(0) --> [].
exponent --> [E], { memberchk(E, `eE`) }, !, sign, digits(N), { N > 0 }.
exponent --> [].
