/*  Questions to the ontology itself: what is a table, what affords sitting, how the Domus
    classes map to KnowRob / SOMA.

    swipl -p library=prolog queries/ontology.pl
*/
:- use_module(library(domus_kb)).
:- use_module(library(semweb/rdf11)).
:- initialization(main, main).

main :-
    forall(kb_is_a(C, table), format("~w is a table~n", [C])),
    forall(kb_class_affords(C, sitting, Via), format("~w affords sitting (~q)~n", [C, Via])),
    forall(( kb_furniture_class(C), kb_external_class(C, IRI) ),
           ( rdf_global_id(Pfx:Local, IRI) -> format("~w ~~ ~w:~w~n", [C, Pfx, Local])
           ; format("~w ~~ ~w~n", [C, IRI]) )).
