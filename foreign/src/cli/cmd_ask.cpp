// `domus ask 'GOAL' [--scene CLOUD [cloud options] [--pose ...]] [--map FILE] [--json]
//  [--explain | --no-explain]`: asks the knowledge base (library(domus_queries) over the world
// map) and prints every solution, after perceiving the scene if one is given.
//
// Text output: one line per solution (`S = dining_table_1, P = point(2.69, 1.31, 0.8088)`,
// floats to 4 decimals), each followed by why it holds (explain/2, as explanation_lines/2
// writes it) when the goal is one of the queries explain/2 knows; `--no-explain` leaves that
// out. `--json`: one object {"transform": [16 numbers, input -> base; only with --scene],
// "solutions": [{"S": ..., "P": [x, y, z]}, ...]}, one key per variable of the goal, in the
// order Prolog gives them (the queries rank best first), full precision; with `--explain`
// every solution also has "explanation": [lines].
//
// The scene is read, levelled, extracted, recognised and perceived in Prolog
// (domus_load_cloud/3, domus_scene/3, scene_recognition/3, perceive/3) with the same cloud
// options as `domus extract`, translated into Prolog options here: --transform (file),
// --camera-height/--pitch, --frame, --param (only those that differ from the default, by the
// core's parameter table) and the depth image options. With no --pose the map frame is the
// scene's base frame.
//
// Exit codes: a goal that is not Prolog text, or --explain for a goal explain/2 does not know,
// is a usage error (2); a Prolog error while perceiving or answering (a missing or bad scene
// file, an unknown predicate, a bad query option) is an input error (1), its message on stderr.
#include <filesystem>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "domus/error.hpp"
#include "domus/input.hpp"
#include "domus/kb.hpp"
#include "domus/params.hpp"
#include "kb_support.hpp"

namespace domus::cli {
namespace {

std::string number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s(buf);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // a Prolog float
  return s;
}

std::string list_text(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + number_text(v[i]);
  return s + "]";
}

std::string param_text(const ParamValue& v) {
  if (const double* d = std::get_if<double>(&v)) return number_text(*d);
  if (const long long* i = std::get_if<long long>(&v)) return std::to_string(*i);
  return std::get<bool>(v) ? "true" : "false";
}

bool same_value(const ParamValue& a, const ParamValue& b) { return a == b; }

// The map <- base transform of --pose: X,Y,YAW (metres, radians) or 16 numbers, row-major.
std::vector<double> pose_matrix(const std::vector<double>& pose) {
  if (pose.size() == 16) return pose;
  if (pose.size() != 3) throw UsageError("--pose takes X,Y,YAW [m, m, rad] or 16 numbers (row-major map <- base)");
  const double c = std::cos(pose[2]), s = std::sin(pose[2]);
  return {c, -s, 0, pose[0], s, c, 0, pose[1], 0, 0, 1, 0, 0, 0, 0, 1};
}

// The variable that carries explanation_lines/2's lines (a user's goal will not name it).
const std::string kExplanationVar = "DomusExplanation__";

// A float for people: 4 decimals without trailing zeros (0.1 mm for metres); tiny values with
// 4 significant digits. --json keeps full precision.
std::string float_text(double v) {
  if (!std::isfinite(v)) return number_text(v);
  char buf[64];
  if (v != 0 && std::abs(v) < 1e-3)
    std::snprintf(buf, sizeof buf, "%.4g", v);
  else
    std::snprintf(buf, sizeof buf, "%.4f", v);
  std::string s(buf);
  if (s.find('.') != std::string::npos && s.find_first_of("eE") == std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s += '0';
  }
  if (s == "-0.0") s = "0.0";
  return s;
}

// A solution's value as Prolog-like text for the text output: floats rounded (float_text),
// binary -, /, = and : infix (polygons are lists of X-Y), atoms quoted when needed.
// The priority of an infix operator written as such (0: written as a plain term), and its type:
// ':' 200 xfy, '/' 400 yfx, '-' 500 yfx, '=' 700 xfx, as in standard Prolog.
int infix_priority(const kb::Value& v) {
  if (!v.is_compound() || v.arity() != 2) return 0;
  const std::string& n = v.name();
  return n == ":" ? 200 : n == "/" ? 400 : n == "-" ? 500 : n == "=" ? 700 : 0;
}

std::string value_text(const kb::Value& v) {
  using K = kb::Value::Kind;
  auto join = [](const std::vector<kb::Value>& items) {
    std::string s;
    for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + value_text(items[i]);
    return s;
  };
  switch (v.kind()) {
    case K::Float:
      return float_text(v.as_number());
    case K::Point: {
      const kb::Point p = v.as_point();
      return "point(" + float_text(p.x) + ", " + float_text(p.y) + ", " + float_text(p.z) + ")";
    }
    case K::List:
      return "[" + join(v.as_list()) + "]";
    case K::Compound: {
      const std::string& n = v.name();
      if (const int pr = infix_priority(v)) {
        // An argument that is itself such an operator is bracketed when the priorities ask for
        // it: 1-(2-3) was written 1-2-3, which reads back as (1-2)-3.
        const int lmax = n == "-" || n == "/" ? pr : pr - 1, rmax = n == ":" ? pr : pr - 1;
        auto arg = [&](const kb::Value& x, int max) {
          const std::string t = value_text(x);
          return infix_priority(x) > max ? "(" + t + ")" : t;
        };
        const std::string a = arg(v.args()[0], lmax), b = arg(v.args()[1], rmax);
        return a + n + (!b.empty() && b[0] == '-' ? " " : "") + b;
      }
      return kb::Value::atom(n).to_text() + "(" + join(v.args()) + ")";
    }
    default:
      return v.to_text();
  }
}

class AskCommand : public Command {
 public:
  CLI::App* setup(CLI::App& app) override {
    auto* sub = app.add_subcommand(
        "ask", "Ask the knowledge base a Prolog goal, e.g. 'place_for(glass, S, P)', and print every solution");
    sub->add_option("goal", goal_, "The goal (Prolog text; a final '.' is optional)")->required();
    opts_ = add_cloud_options(sub, args_, /*positional=*/false);
    sub->add_option("--scene", args_.cloud, "The scene to perceive first: a point cloud or depth image (same as --cloud)")
        ->excludes(sub->get_option("--cloud"));
    sub->add_option("--pose", pose_, "Robot pose map <- base: X,Y,YAW [m, m, rad] or 16 numbers row-major")
        ->delimiter(',')
        ->expected(1, 16)
        ->type_name("X,Y,YAW|16 NUMBERS");
    sub->add_option("--map", map_, "World map journal to attach (created if missing; updated by --scene)");
    sub->add_option("--load", files_, "Extra Prolog file to load first (repeatable)");
    sub->add_option("--ontology", ontologies_, "Extra ontology file (Turtle/RDF) to load (repeatable)");
    auto* ex = sub->add_flag("--explain", explain_,
                             "Explain every solution (default for the queries explain/2 knows, in text output); "
                             "with --json adds \"explanation\" to each solution");
    sub->add_flag("--no-explain", no_explain_, "Print the solutions only")->excludes(ex);
    sub->add_flag("--json", json_, "Print one JSON object {\"transform\", \"solutions\"} on stdout");
    sub->add_option("--max-solutions", max_solutions_,
                    "Stop after this many solutions (a goal such as between(1, inf, X) has no end); "
                    "the JSON then has \"truncated\": true")
        ->check(CLI::Range(1, 1000000))
        ->capture_default_str();
    return sub;
  }

  int run() override {
    const bool have_scene = !args_.cloud.empty();
    if (!have_scene && !pose_.empty()) throw UsageError("--pose needs --scene");
    for (double v : pose_)  // (pasted into the goal, inf and nan were Prolog terms of their own)
      if (!std::isfinite(v)) throw UsageError("--pose: " + number_text(v) + " is not a finite number");
    if (!have_scene) {  // the cloud's options were ignored without a word
      std::vector<CLI::Option*> cloud_opts = {opts_.transform, opts_.height, opts_.pitch, opts_.frame};
      cloud_opts.insert(cloud_opts.end(), opts_.depth.begin(), opts_.depth.end());
      for (CLI::Option* o : cloud_opts)
        if (o && o->count() > 0) throw UsageError(o->get_name() + " needs --scene");
      if (!args_.params.empty()) throw UsageError("--param needs --scene");
    }
    const std::vector<double> pose = pose_.empty() ? std::vector<double>{} : pose_matrix(pose_);
    Prepared p;
    if (have_scene) p = prepare(args_, opts_);
    std::string goal = goal_;
    while (!goal.empty() && (goal.back() == '.' || std::isspace(static_cast<unsigned char>(goal.back()))))
      goal.pop_back();
    if (goal.empty()) throw UsageError("the goal is empty");

    std::vector<kb::Solution> solutions;
    std::vector<double> transform;
    bool explained = false;
    {
      StdoutToStderr guard;  // Prolog's own output must not spoil --json
      kb::Options ko;
      for (const std::string& f : files_)  // (Prolog said "does not exist (is a directory)")
        if (std::filesystem::exists(f) && !std::filesystem::is_regular_file(f))
          throw Error(ErrorKind::permission, "--load " + f + ": a directory or a device, not a Prolog file", f);
      kb::KnowledgeBase& kb = cli_knowledge_base(ko);
      try {
        kb.once("use_module(library(domus_kb)), use_module(library(domus_map)), use_module(library(domus_queries))");
        // --load files after the libraries they extend: loaded first, a file's
        // domus_queries:agent_posture/3 facts were abolished when the module was loaded
        for (const std::string& f : files_) kb.load_file(f);
        // The goal is parsed (and its syntax checked) on its own, before anything is perceived:
        // pasted into a wrapper, a comment in it swallowed the wrapper's brackets and
        // 'true), (fail' called the wrapper with two arguments.
        const bool explainable =
            kb.once("term_string(_DomusGoal, " + quoted(goal) + "), domus_queries:explainable_goal(_DomusGoal)")
                .has_value();
        if (explain_ && !explainable)
          throw UsageError("--explain: explain/2 knows the queries place_for/3,4, supporting_surface/1,2, "
                           "can_sit/3, can_lie/3, free_surface/2, stands_on/2 and furniture_near/4; "
                           "this goal is none of them");
        explained = explainable && !no_explain_ && (explain_ || !json_);
        for (const auto& o : ontologies_) kb.once("domus_kb:kb_load_ontology(" + quoted(o) + ")");
        if (!map_.empty()) kb.once("domus_map:map_attach(" + quoted(map_) + ")");
        if (have_scene) {
          try {
            transform = perceive_scene(kb, p, pose);
          } catch (const kb::PrologError& e) {
            // The scene's own error, as `domus extract` gives it: SWI-Prolog's message showed the
            // cloud blob as the culprit (`<domus_cloud>(0x...)`), or the file's path in doubled
            // quotes (file `'/x.pcd'' does not exist).
            const kb::Value& t = e.term();
            if (t.is_compound() && t.name() == "error" && t.arity() == 2 && t.args()[0].is_compound() &&
                t.args()[1].is_compound() && t.args()[1].name() == "context" && t.args()[1].arity() == 2) {
              const kb::Value& msg = t.args()[1].args()[1];
              const std::string text = msg.is_string() ? msg.as_string() : msg.is_atom() ? msg.as_atom() : "";
              const kb::Value& formal = t.args()[0];
              const std::string kind = formal.name();
              const kb::Value& culprit = formal.args().back();
              const bool about_file = culprit.is_atom() && culprit.as_atom() == args_.cloud;
              if (!text.empty() && (about_file || e.term_text().find("<domus_cloud>") != std::string::npos))
                throw Error(kind == "existence_error" ? ErrorKind::existence : ErrorKind::domain, text);
            }
            throw;
          }
        }
        // one more than shown, to tell a goal with exactly max_solutions_ from one with more
        const std::size_t ask_for = max_solutions_ + 1;
        // (a newline ends a % comment at the end of the goal)
        solutions = explained ? kb.ask("domus_queries:explain((" + goal + "\n), _DomusWhy), " +
                                           "domus_queries:explanation_lines(_DomusWhy, " + kExplanationVar + ")",
                                       ask_for)
                              : kb.ask(goal, ask_for);
        // A query about the world (a predicate of library(domus_queries) or library(domus_map)
        // in the goal) without an answer, on an empty map: said, as a hint, on stderr, with
        // why the map is empty.
        if (solutions.empty() &&
            kb.once("term_string(T, " + quoted(goal) + "), sub_term(S, T), callable(S), functor(S, N, A), " +
                    "member(M, [domus_queries, domus_map]), module_property(M, exports(E)), memberchk(N/A, E), " +
                    "\\+ domus_map:map_instance(_, _, _)"))
          warn("no solution: the world map is empty (" +
               (have_scene ? "the --scene frame " + args_.cloud + " gave no recognised furniture"
                           : std::string("no --scene, --map or --load gave it furniture")) +
               ")");
        // closes the journal and releases its lock (the embedded Prolog runs no at_halt hooks)
        if (!map_.empty()) kb.once("domus_map:map_detach");
      } catch (const kb::PrologError& e) {
        if (e.term_text().find("syntax_error") != std::string::npos)
          throw UsageError(std::string("the goal is not Prolog: ") + e.what());
        throw;
      }
    }
    const bool truncated = solutions.size() > max_solutions_;
    if (truncated) solutions.resize(max_solutions_);
    if (json_) {
      std::ostringstream os;
      os << "{";
      if (have_scene) {
        os << "\"transform\": [";
        for (std::size_t i = 0; i < transform.size(); ++i) os << (i ? ", " : "") << number_text(transform[i]);
        os << "], ";
      }
      os << "\"solutions\": [";
      for (std::size_t i = 0; i < solutions.size(); ++i) {
        std::vector<std::pair<std::string, kb::Value>> vars;
        const kb::Value* why = nullptr;
        for (const auto& b : solutions[i]) {
          if (explained && b.first == kExplanationVar)
            why = &b.second;
          else
            vars.push_back(b);
        }
        std::string obj = kb::to_json(kb::Solution(vars));
        if (why) {
          obj.pop_back();  // the closing brace
          obj += std::string(vars.empty() ? "" : ", ") + "\"explanation\": " + kb::to_json(*why) + "}";
        }
        os << (i ? ", " : "") << obj;
      }
      os << "]" << (truncated ? ", \"truncated\": true" : "") << "}";
      std::cout << os.str() << std::endl;
      return 0;
    }
    if (solutions.empty()) {
      std::cout << "false." << std::endl;
      return 0;
    }
    for (const auto& s : solutions) {
      std::string line;
      const kb::Value* why = nullptr;
      for (const auto& [name, value] : s) {
        if (explained && name == kExplanationVar) {
          why = &value;
          continue;
        }
        if (value.is_variable()) continue;  // left unbound, as the Prolog top level does
        line += (line.empty() ? "" : ", ") + name + " = " + value_text(value);
      }
      std::cout << (line.empty() ? "true." : line) << std::endl;
      if (why && why->is_list()) {
        std::cout << "  because:" << std::endl;
        for (const auto& w : why->as_list())
          std::cout << "    - " << (w.is_string() ? w.as_string() : w.to_text()) << std::endl;
      }
    }
    if (truncated)
      std::cerr << "domus ask: stopped after " << max_solutions_ << " solutions (--max-solutions)" << std::endl;
    return 0;
  }

 private:
  // Perceives the scene in Prolog; returns its input -> base transform.
  std::vector<double> perceive_scene(kb::KnowledgeBase& kb, Prepared& p, const std::vector<double>& pose) {
    std::vector<std::string> scene_opts, load_opts;
    if (!args_.transform_file.empty()) {
      const Eigen::Matrix4d T = domus::read_transform_file(args_.transform_file);
      std::vector<double> v(16);
      for (int i = 0; i < 16; ++i) v[i] = T(i / 4, i % 4);
      scene_opts.push_back("transform(" + list_text(v) + ")");
    } else if (p.pipeline.camera_height_m) {
      scene_opts.push_back("camera_height(" + number_text(*p.pipeline.camera_height_m) + ")");
      scene_opts.push_back("pitch(" + number_text(p.pipeline.camera_pitch_deg.value_or(0.0)) + ")");
    } else {
      scene_opts.push_back(std::string("frame(") + domus::to_string(p.pipeline.levelling.frame) + ")");
    }
    const ExtractionParams ex0;
    const LevellingParams lv0;
    for (const auto& info : param_table()) {
      if (info.name == "keep_indices") continue;
      const ParamValue v = get_param(info, p.pipeline.extraction, p.pipeline.levelling);
      if (!same_value(v, get_param(info, ex0, lv0))) scene_opts.push_back(info.option + "(" + param_text(v) + ")");
    }
    if (p.depth_png) {
      load_opts = {"fx(" + number_text(p.depth.fx) + ")", "fy(" + number_text(p.depth.fy) + ")",
                   "cx(" + number_text(p.depth.cx) + ")", "cy(" + number_text(p.depth.cy) + ")",
                   "depth_scale(" + number_text(p.depth.depth_scale_m) + ")",
                   "max_depth(" + number_text(p.depth.max_depth_m) + ")",
                   std::string("depth_encoding(") + args_.depth_encoding + ")"};
    }
    auto join = [](const std::vector<std::string>& v) {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
      return s + "]";
    };
    const std::string pose_text = pose.empty() ? "identity" : list_text(pose);
    const std::string g = "domus_load_cloud(" + quoted(args_.cloud) + ", C, " + join(load_opts) + "), " +
                          "domus_scene(C, Scene, " + join(scene_opts) + "), Scene = scene(T, _, _, _), " +
                          "domus_map:scene_recognition(Scene, Rec, []), " +
                          "domus_map:perceive(Rec, " + pose_text + ", [cloud(C)])";
    const auto s = kb.once(g);
    if (!s) throw domus::Error(domus::ErrorKind::internal, "perceiving the scene failed");
    std::vector<double> t;
    for (const auto& v : (*s)["T"].as_list()) t.push_back(v.as_number());
    return t;
  }

  std::string goal_;
  CloudArgs args_;
  CloudOptions opts_;
  std::vector<double> pose_;
  std::string map_;
  std::vector<std::string> files_, ontologies_;
  bool explain_ = false;
  bool no_explain_ = false;
  bool json_ = false;
  std::size_t max_solutions_ = 1000;
};

}  // namespace

DOMUS_REGISTER_COMMAND(AskCommand);

}  // namespace domus::cli
