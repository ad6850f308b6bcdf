// The embedded knowledge base (libdomus_kb): solutions, typed values, errors, threads.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "domus/kb.hpp"
#include "domus/learn.hpp"

using domus::kb::KnowledgeBase;
using domus::kb::Point;
using domus::kb::PrologError;
using domus::kb::Value;
using domus::kb::Var;

namespace {

KnowledgeBase& kb() {
  static KnowledgeBase k;  // SWI-Prolog and library(domus), once for the whole test program
  return k;
}

}  // namespace

TEST(KnowledgeBase, LoadsDomusFromTheSourceTree) {
  EXPECT_EQ(kb().prolog_dir(), std::string(DOMUS_SOURCE_DIR) + "/prolog");
  // library(domus) is loaded with its foreign library: a foreign predicate answers.
  auto s = kb().once("domus_live_clouds(N)");
  ASSERT_TRUE(s);
  EXPECT_TRUE((*s)["N"].is_integer());
  EXPECT_GE((*s)["N"].as_integer(), 0);
}

TEST(KnowledgeBase, AllSolutionsInOrder) {
  auto sols = kb().ask("member(X-Y, [1-a, 2-b, 3-c])");
  ASSERT_EQ(sols.size(), 3u);
  EXPECT_EQ(sols[0]["X"].as_integer(), 1);
  EXPECT_EQ(sols[1]["Y"].as_atom(), "b");
  EXPECT_EQ(sols[2]["X"].as_integer(), 3);
  ASSERT_EQ(sols[0].size(), 2u);
  EXPECT_EQ(sols[0].bindings()[0].first, "X");  // order of first appearance
  EXPECT_EQ(sols[0].bindings()[1].first, "Y");
}

TEST(KnowledgeBase, FailureIsNoSolutionAndUnderscoreVariablesAreHidden) {
  EXPECT_TRUE(kb().ask("member(_, [])").empty());
  EXPECT_FALSE(kb().once("fail."));
  auto s = kb().once("_Hidden = 1, Shown = 2");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->size(), 1u);
  EXPECT_FALSE(s->has("_Hidden"));
  EXPECT_EQ((*s)["Shown"].as_integer(), 2);
  EXPECT_THROW((*s)["Missing"], std::out_of_range);
  // A goal without variables that succeeds: one empty solution.
  auto yes = kb().ask("true");
  ASSERT_EQ(yes.size(), 1u);
  EXPECT_TRUE(yes[0].empty());
}

TEST(KnowledgeBase, MaxSolutionsStopsEarly) {
  auto sols = kb().ask("between(1, inf, X)", 4);
  ASSERT_EQ(sols.size(), 4u);
  EXPECT_EQ(sols[3]["X"].as_integer(), 4);
}

TEST(KnowledgeBase, TypedValues) {
  auto s = kb().once(
      "I = -7, F = 2.5, A = 'hello world', S = \"text\", P = point(1, 2.5, -3), "
      "L = [1, [], [a]], C = footprint([0.5-1]), V = _, B = 123456789012345678901234567890, "
      "U = 'ünïcode'");
  ASSERT_TRUE(s);
  const auto& r = *s;
  EXPECT_EQ(r["I"].as_integer(), -7);
  EXPECT_DOUBLE_EQ(r["F"].as_number(), 2.5);
  EXPECT_TRUE(r["F"].is_float());
  EXPECT_EQ(r["A"].as_atom(), "hello world");
  EXPECT_EQ(r["S"].as_string(), "text");
  EXPECT_EQ(r["P"].as_point(), (Point{1, 2.5, -3}));
  ASSERT_TRUE(r["L"].is_list());
  ASSERT_EQ(r["L"].as_list().size(), 3u);
  EXPECT_TRUE(r["L"].as_list()[1].is_list());
  EXPECT_TRUE(r["L"].as_list()[1].as_list().empty());
  EXPECT_EQ(r["L"].as_list()[2].as_list()[0].as_atom(), "a");
  ASSERT_TRUE(r["C"].is_compound());
  EXPECT_EQ(r["C"].name(), "footprint");
  EXPECT_EQ(r["C"].arity(), 1u);
  const Value& pair = r["C"].args()[0].as_list()[0];
  EXPECT_EQ(pair.name(), "-");
  EXPECT_DOUBLE_EQ(pair.args()[0].as_number(), 0.5);
  EXPECT_EQ(pair.args()[1].as_integer(), 1);
  EXPECT_TRUE(r["V"].is_variable());
  EXPECT_EQ(r["B"].kind(), Value::Kind::Other);  // beyond 64 bits
  EXPECT_EQ(r["B"].text(), "123456789012345678901234567890");
  EXPECT_EQ(r["U"].as_atom(), "\xC3\xBCn\xC3\xAF" "code");
  // Asking for the wrong kind says what it is.
  try {
    r["A"].as_integer();
    FAIL() << "no TypeMismatch";
  } catch (const domus::kb::TypeMismatch& e) {
    EXPECT_NE(std::string(e.what()).find("found atom 'hello world'"), std::string::npos) << e.what();
  }
  // point/3 with a non-number argument is an ordinary compound.
  auto q = kb().once("P = point(a, 1, 2)");
  EXPECT_TRUE((*q)["P"].is_compound());
}

TEST(KnowledgeBase, ValuesWriteBackAsProlog) {
  Value v = Value::list({Value::atom("it's"), Value::string("a \"b\""), Value::point(1, 2, 3.25),
                         Value::compound("-", {Value(1), Value(0.1)}), Value::atom("plain")});
  EXPECT_EQ(v.to_text(), "['it\\'s',\"a \\\"b\\\"\",point(1.0,2.0,3.25),'-'(1,0.1),plain]");
  // ... and Prolog reads that text back to an equal term.
  auto s = kb().once("X = " + v.to_text());
  ASSERT_TRUE(s);
  EXPECT_EQ((*s)["X"], v);
  EXPECT_EQ(domus::kb::quoted("data/a b.pcd"), "'data/a b.pcd'");
  EXPECT_EQ(domus::kb::quoted("caf\xc3\xa9 \xf0\x9f\x98\x80"), "'caf\xc3\xa9 \xf0\x9f\x98\x80'");  // UTF-8 passes
  EXPECT_THROW(domus::kb::quoted("\xff\xc3"), std::invalid_argument);  // not UTF-8: it came back as 4 bytes
  EXPECT_THROW(domus::kb::quoted("\xed\xa0\x80"), std::invalid_argument);  // a surrogate
}

TEST(KnowledgeBase, TypedQueryWithVariables) {
  auto sols = kb().ask("nth1", {Var{"I"}, Value::list({Value::atom("a"), Value::point(0, 0, 1)}), Var{"E"}});
  ASSERT_EQ(sols.size(), 2u);
  EXPECT_EQ(sols[0]["I"].as_integer(), 1);
  EXPECT_EQ(sols[0]["E"].as_atom(), "a");
  EXPECT_EQ(sols[1]["E"].as_point(), (Point{0, 0, 1}));
  // A variable named twice is one variable.
  auto same = kb().ask("=", {Value::compound("f", {Var{"X"}, Value(3)}), Value::compound("f", {Value(2), Var{"X"}})});
  EXPECT_TRUE(same.empty());
  // A real domus predicate with the typed form.
  auto opts = kb().once("domus_default_options", {Value::atom("extract"), Var{"Options"}});
  ASSERT_TRUE(opts);
  ASSERT_TRUE((*opts)["Options"].is_list());
  bool found_floor_cut = false;
  for (const auto& o : (*opts)["Options"].as_list())
    if (o.is_compound() && o.name() == "floor_cut") {
      found_floor_cut = true;
      EXPECT_DOUBLE_EQ(o.args()[0].as_number(), 0.10);
    }
  EXPECT_TRUE(found_floor_cut) << (*opts)["Options"].to_text();
  // Module-qualified predicate names.
  auto len = kb().once("lists:max_list", {Value::list({Value(3), Value(9), Value(4)}), Var{"M"}});
  EXPECT_EQ((*len)["M"].as_integer(), 9);
  // UTF-8 text arrives as the same characters; text that is not UTF-8 is refused, not
  // re-encoded into other characters.
  auto len2 = kb().once("atom_length", {Value::atom("caf\xc3\xa9"), Var{"L"}});
  ASSERT_TRUE(len2);
  EXPECT_EQ((*len2)["L"].as_integer(), 4);
  auto len3 = kb().once("string_length", {Value::string("\xf0\x9f\x98\x80"), Var{"L"}});
  ASSERT_TRUE(len3);
  EXPECT_EQ((*len3)["L"].as_integer(), 1);
  auto len4 = kb().once("arg", {Value(1), Value::other("f('caf\xc3\xa9')"), Var{"A"}});
  ASSERT_TRUE(len4);
  EXPECT_EQ((*len4)["A"].as_atom(), "caf\xc3\xa9");
  auto len5 = kb().once("atom_length('caf\xc3\xa9', L)");
  ASSERT_TRUE(len5);
  EXPECT_EQ((*len5)["L"].as_integer(), 4);
  EXPECT_THROW(kb().once("atom_length", {Value::atom("\xff\xc3"), Var{"L"}}), std::invalid_argument);
  EXPECT_THROW(kb().once("atom_length('\xff', L)"), std::invalid_argument);
  EXPECT_THROW(kb().once("arg", {Value(1), Value::other("f('\xc3')"), Var{"A"}}), std::invalid_argument);
  EXPECT_THROW(kb().load_file("/tmp/\xff.pl"), std::invalid_argument);
  EXPECT_THROW(kb().once("string_length", {Value::string("a\xc3"), Var{"L"}}), std::invalid_argument);
  EXPECT_THROW(kb().once("functor", {Value::compound("f\xff", {Value(1)}), Var{"N"}, Var{"A"}}), std::invalid_argument);
}

// An answer of two million atoms (and one of as many unbound variables) comes back whole: the
// text of each was left on SWI-Prolog's stacked string buffers, which ran out and aborted the
// program ("Too many stacked strings").
TEST(KnowledgeBase, HugeAnswersDoNotExhaustStringBuffers) {
  auto atoms = kb().once("length(L, 2000000), maplist(=(a), L)");
  ASSERT_TRUE(atoms);
  ASSERT_EQ((*atoms)["L"].as_list().size(), 2000000u);
  EXPECT_EQ((*atoms)["L"].as_list().back().as_atom(), "a");
  auto vars = kb().once("length(L, 2000000)");
  ASSERT_TRUE(vars);
  ASSERT_EQ((*vars)["L"].as_list().size(), 2000000u);
  EXPECT_TRUE((*vars)["L"].as_list()[0].is_variable());
}

TEST(KnowledgeBase, PrologErrorsBecomePrologError) {
  try {
    kb().ask("domus_load_cloud('/nonexistent/x.pcd', C)");
    FAIL() << "no PrologError";
  } catch (const PrologError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/nonexistent/x.pcd"), std::string::npos) << what;
    EXPECT_NE(what.find("not exist"), std::string::npos) << what;
    ASSERT_TRUE(e.term().is_compound());
    EXPECT_EQ(e.term().name(), "error");
    EXPECT_EQ(e.term().args()[0].name(), "existence_error");
    EXPECT_EQ(e.term().args()[0].args()[0].as_atom(), "file");
    EXPECT_EQ(e.term_text().rfind("error(existence_error(file,'/nonexistent/x.pcd')", 0), 0u) << e.term_text();
  }
  try {
    kb().ask("atom_length(X, L)");
    FAIL() << "no PrologError";
  } catch (const PrologError& e) {
    EXPECT_NE(std::string(e.what()).find("not sufficiently instantiated"), std::string::npos) << e.what();
  }
  try {
    kb().ask("member(X, [1,2)");
    FAIL() << "no PrologError";
  } catch (const PrologError& e) {
    EXPECT_EQ(e.term().args()[0].name(), "syntax_error") << e.term_text();
  }
  EXPECT_THROW(kb().ask("no_such_predicate_anywhere(1)"), PrologError);
  EXPECT_THROW(kb().ask("   "), PrologError);
  // Text after the goal is a syntax error (it was dropped: "X = 1. Y = 2" gave X only).
  EXPECT_THROW(kb().ask("X = 1. Y = 2"), PrologError);
  // A query cannot end the program that embeds the knowledge base (halt(3) exited it).
  try {
    kb().ask("halt(3)");
    FAIL() << "no PrologError";
  } catch (const PrologError& e) {
    EXPECT_EQ(e.term().args()[0].name(), "permission_error") << e.term_text();
  }
  EXPECT_EQ(kb().ask("catch(halt, error(permission_error(halt, _, _), _), true)").size(), 1u);
  // An answer nested 30,000 deep is converted down to 1,000 levels (it overflowed the stack).
  {
    const auto sols = kb().ask("length(L, 30000), foldl([_, A, f(A)]>>true, L, x, X)");
    ASSERT_EQ(sols.size(), 1u);
    const Value* v = &sols[0].at("X");
    int depth = 0;
    while (v->is_compound() && v->name() == "f") {
      v = &v->args()[0];
      ++depth;
    }
    EXPECT_EQ(depth, 1001);
    EXPECT_EQ(v->kind(), Value::Kind::Other);
  }
  // A user's throw/1 with any ball.
  try {
    kb().ask("throw(my_ball(42))");
    FAIL() << "no PrologError";
  } catch (const PrologError& e) {
    EXPECT_EQ(e.term(), Value::compound("my_ball", {Value(42)}));
  }
  // After errors the engine still answers.
  EXPECT_EQ(kb().ask("X = 1").size(), 1u);
}

TEST(KnowledgeBase, MissingHooksAndFilesAreErrors) {
  domus::kb::Options o;
  o.map_file = "/tmp/some_map.pl";
  try {
    KnowledgeBase k(o);
    FAIL() << "no PrologError";
  } catch (const PrologError& e) {
    EXPECT_NE(std::string(e.what()).find("domus_embed:load_map/1"), std::string::npos) << e.what();
  }
  domus::kb::Options f;
  f.files = {"/nonexistent/rules.pl"};
  EXPECT_THROW(KnowledgeBase k(f), PrologError);
  domus::kb::Options d;
  d.prolog_dir = "/nonexistent";
  EXPECT_THROW(KnowledgeBase k(d), PrologError);
  domus::kb::Options l;
  l.libraries = {"domus_no_such_library"};
  try {
    KnowledgeBase k(l);
    FAIL() << "no PrologError";
  } catch (const PrologError& e) {
    EXPECT_NE(std::string(e.what()).find("domus_no_such_library"), std::string::npos) << e.what();
    EXPECT_EQ(e.term().args()[0].name(), "existence_error") << e.term_text();
  }
}

TEST(KnowledgeBase, FilesAndTheMapHook) {
  kb();
  const std::string file = ::testing::TempDir() + "domus_test_kb_rules.pl";
  {
    std::ofstream out(file);
    out << ":- multifile domus_embed:load_map/1.\n"
           "domus_embed:load_map(F) :- assertz(user:test_kb_map(F)).\n"
           "test_kb_rule(X, Y) :- Y is X * 2.\n";
  }
  domus::kb::Options o;
  o.files = {file};
  o.map_file = "/some/where/map.db";
  KnowledgeBase k(o);  // shares the running Prolog with kb()
  auto m = kb().once("test_kb_map(F)");
  ASSERT_TRUE(m);
  EXPECT_EQ((*m)["F"].as_atom(), "/some/where/map.db");
  auto r = kb().once("test_kb_rule", {Value(21), Var{"Y"}});
  ASSERT_TRUE(r);
  EXPECT_EQ((*r)["Y"].as_integer(), 42);
  std::remove(file.c_str());
}

// Options::model_dirs and Options::ontologies: a model directory of a planner's own (a stool
// made from the chair model) and an ontology file; missing ones are PrologErrors.
TEST(KnowledgeBase, ModelDirectoriesAndOntologies) {
  kb();
  const std::string dir = ::testing::TempDir() + "domus_test_kb_models_" + std::to_string(::getpid());
  ASSERT_EQ(std::system(("mkdir -p '" + dir + "' && sed 's/(chair,/(test_stool,/' '" DOMUS_SOURCE_DIR
                         "/models/chair.pl' > '" + dir + "/test_stool.pl'").c_str()),
            0);
  EXPECT_FALSE(kb().once("catch(domus_models:domus_model(test_stool), _, fail)"));
  domus::kb::Options m;
  m.model_dirs = {dir};
  KnowledgeBase with_models(m);
  EXPECT_TRUE(kb().once("domus_models:domus_model(test_stool)"));
  EXPECT_TRUE(kb().once("domus_models:domus_model(chair)"));  // the repository's models stay
  std::system(("rm -rf '" + dir + "'").c_str());
  try {
    domus::kb::Options bad;
    bad.model_dirs = {"/nonexistent/models"};
    KnowledgeBase k(bad);
    FAIL() << "no PrologError";
  } catch (const PrologError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/models"), std::string::npos) << e.what();
    EXPECT_EQ(e.term().args()[0].name(), "existence_error") << e.term_text();
  }

  const std::string ttl = std::string(DOMUS_SOURCE_DIR) + "/ontology/domus.ttl";
  domus::kb::Options o;
  o.ontologies = {ttl};
  KnowledgeBase with_ontology(o);
  auto loaded = kb().once("domus_kb:kb_ontology_loaded(Fs)");
  ASSERT_TRUE(loaded);
  bool found = false;
  for (const auto& f : (*loaded)["Fs"].as_list()) found = found || f.as_atom() == ttl;
  EXPECT_TRUE(found) << (*loaded)["Fs"].to_text();
  domus::kb::Options bad;
  bad.ontologies = {"/nonexistent/extra.ttl"};
  EXPECT_THROW(KnowledgeBase k(bad), PrologError);
}

// An instance model made in Prolog (domus_instance_model/4) gets the epsilon floors of a
// learned one (docs/models.md §6): the numbers written in prolog/domus_models.pl are
// domus::LearnParams' defaults.
TEST(KnowledgeBase, InstanceModelEpsilonsAreTheLearnedFloors) {
  const domus::LearnParams lp;
  auto eps = [](const std::string& feature, double value) {
    const auto s = kb().once("use_module(library(domus_models)), domus_models:instance_epsilon(learned, " + feature +
                             ", " + std::to_string(value) + ", E)");
    EXPECT_TRUE(s) << feature;
    return s ? (*s)["E"].as_number() : -1.0;
  };
  EXPECT_DOUBLE_EQ(eps("height", 0.5), lp.min_height_eps_m);
  EXPECT_DOUBLE_EQ(eps("height_dev", 0.01), lp.min_height_dev_eps_m);
  EXPECT_DOUBLE_EQ(eps("area", 0.01), lp.min_area_eps_m2);
  EXPECT_DOUBLE_EQ(eps("area", 2.0), lp.min_area_eps_frac * 2.0);
}

TEST(KnowledgeBase, JsonInTheFormOfDomusAsk) {
  auto sols = kb().ask("member(S-P, [h0-point(1, 2.5, 0.75), 'it''s'-[1, \"x\", f(a)]]), V = _");
  EXPECT_EQ(domus::kb::to_json(sols),
            "{\"solutions\": [{\"S\": \"h0\", \"P\": [1, 2.5, 0.75], \"V\": null}, "
            "{\"S\": \"it's\", \"P\": [1, \"x\", {\"name\": \"f\", \"args\": [\"a\"]}], \"V\": null}]}");
  EXPECT_EQ(domus::kb::to_json(Value::string("a\"b\\\n")), "\"a\\\"b\\\\\\n\"");
  EXPECT_EQ(domus::kb::to_json(Value(std::nan(""))), "null");
}

TEST(KnowledgeBase, PerceiveCallsTheWorldMapHook) {
  try {
    kb().perceive("/tmp/x.pcd");
    FAIL() << "no PrologError";
  } catch (const PrologError& e) {
    EXPECT_NE(std::string(e.what()).find("domus_serve:perceive/2"), std::string::npos) << e.what();
  }
  kb().ask("assertz((domus_serve:perceive(F, M) :- assertz(user:test_kb_perceived(F, M))))");
  std::vector<double> pose(16, 0.0);
  pose[0] = pose[5] = pose[10] = pose[15] = 1;
  pose[3] = 2.5;  // 2.5 m forward in the map
  kb().perceive("/tmp/a.pcd", pose);
  kb().perceive("/tmp/b.pcd");
  auto got = kb().ask("test_kb_perceived(F, M)");
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0]["F"].as_atom(), "/tmp/a.pcd");
  ASSERT_EQ(got[0]["M"].as_list().size(), 16u);
  EXPECT_DOUBLE_EQ(got[0]["M"].as_list()[3].as_number(), 2.5);
  EXPECT_EQ(got[1]["M"].as_atom(), "identity");
  EXPECT_THROW(kb().perceive("/tmp/c.pcd", {1, 2, 3}), std::invalid_argument);
}

TEST(KnowledgeBase, FourThreadsQueryAtOnce) {
  kb();
  constexpr int kThreads = 4, kRounds = 200;
  std::atomic<int> ok{0}, bad{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([t, &ok, &bad] {
      for (int i = 0; i < kRounds; ++i) {
        const int n = t * 1000 + i;
        try {
          auto sols = kb().ask("between(1, " + std::to_string(n % 7 + 1) + ", X), Y is X * " + std::to_string(n));
          bool good = sols.size() == static_cast<std::size_t>(n % 7 + 1);
          for (std::size_t k = 0; good && k < sols.size(); ++k)
            good = sols[k]["Y"].as_integer() == static_cast<std::int64_t>(k + 1) * n;
          // errors on one thread do not disturb the others
          if (i % 10 == 0) {
            try {
              kb().ask("atom_length(1, a)");
              good = false;
            } catch (const PrologError&) {
            }
          }
          (good ? ok : bad)++;
        } catch (...) {
          bad++;
        }
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(bad.load(), 0);
  EXPECT_EQ(ok.load(), kThreads * kRounds);
}
