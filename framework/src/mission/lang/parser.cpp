// Mission parser and validator: XML (tinyxml2) -> Mission, checking every
// element and attribute against the language's and the components'
// declarations and collecting all errors before giving up.
#include "aerondt/mission/parser.hpp"

#include "aerondt/core/error.hpp"
#include "aerondt/map/targets_file.hpp"
#include "aerondt/mission/language.hpp"
#include "suggest.hpp"

#include <fmt/format.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace aerondt::mission {

namespace fs = std::filesystem;
using detail::closest;
using detail::joinNames;

std::string Diagnostic::text() const {
  std::string s = loc.file.empty() ? "<input>" : loc.file;
  if (loc.line > 0) s += ":" + std::to_string(loc.line);
  s += ": ";
  if (severity == Severity::Warning) s += "warning: ";
  return s + message;
}

int MissionLoadResult::errorCount() const {
  int n = 0;
  for (const auto& d : diagnostics) n += d.severity == Diagnostic::Severity::Error ? 1 : 0;
  return n;
}

const char* toString(TargetOrder o) {
  switch (o) {
    case TargetOrder::AsListed: return "as_listed";
    case TargetOrder::Nearest: return "nearest";
    case TargetOrder::Optimized: return "optimized";
  }
  return "?";
}
const char* toString(FailurePolicy p) {
  switch (p) {
    case FailurePolicy::Skip: return "skip";
    case FailurePolicy::Abort: return "abort";
    case FailurePolicy::Retry: return "retry";
  }
  return "?";
}
const char* toString(BreachAction a) {
  return a == BreachAction::BackOff ? "back_off" : "return_home";
}

namespace {

Diagnostic makeDiag(Diagnostic::Severity sev, SourceLoc loc, std::string msg) {
  Diagnostic d;
  d.severity = sev;
  d.loc = std::move(loc);
  d.message = std::move(msg);
  return d;
}

struct FileCtx {
  std::string display;  ///< path as shown in errors
  fs::path dir;         ///< its folder (display form)
};

struct Item {
  const tinyxml2::XMLElement* e = nullptr;
  const FileCtx* file = nullptr;
  [[nodiscard]] SourceLoc loc() const { return {file->display, e->GetLineNum()}; }
  [[nodiscard]] std::string name() const { return e->Name(); }
};

const std::set<std::string> kComponentElements = {"Platform", "Controller", "NdtSensor", "Map",
                                                  "Planner"};
const std::set<std::string> kControlElements = {"Sequence", "Fallback",      "Retry",
                                                "Timeout",  "ForEachTarget", "Call"};

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  const auto e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<std::string> splitComma(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string part;
  while (std::getline(in, part, ',')) {
    part = trim(part);
    if (!part.empty()) out.push_back(part);
  }
  return out;
}

std::vector<std::string> declNames(const std::vector<ParamDecl>& decls) {
  std::vector<std::string> n;
  for (const auto& d : decls) n.push_back(d.name);
  return n;
}

const ParamDecl* findDecl(const std::vector<ParamDecl>& decls, const std::string& name) {
  for (const auto& d : decls)
    if (d.name == name) return &d;
  return nullptr;
}

/// Normal form of a folder path without a trailing separator, so that
/// lexically_relative() against it works.
fs::path dirForm(const fs::path& p) {
  fs::path n = p.lexically_normal();
  if (!n.has_filename() && n.has_parent_path() && n != n.root_path()) n = n.parent_path();
  return n;
}

class Parser {
 public:
  Parser(const plugin::Registry& reg, const LoadOptions& opt) : reg_(reg), opt_(opt) {
    step_names_ = reg_.names(plugin::Kind::MissionStep);
  }

  MissionLoadResult parseTop(const std::string& xml, const std::string& path) {
    Mission m;
    m.file = path;
    const fs::path p(path);
    m.folder = p.parent_path().string();
    root_dir_ = p.parent_path().empty() ? fs::path(".") : p.parent_path();
    std::error_code ec;
    root_canonical_ = dirForm(fs::weakly_canonical(fs::absolute(root_dir_, ec), ec));
    if (ec) root_canonical_ = dirForm(fs::absolute(root_dir_));
    const fs::path canon_self = fs::weakly_canonical(fs::absolute(p, ec), ec);
    include_stack_.push_back(canon_self.string());

    const FileCtx* ctx = addFile(path);
    const tinyxml2::XMLElement* root = parseDoc(xml, *ctx);
    if (root != nullptr) parseMissionElement(Item{root, ctx}, m);
    if (hasStep(m.root, "Identify")) m.identify = false;
    for (const auto& [name, body] : m.procedures) {
      if (hasStep(body, "Identify")) m.identify = false;
    }
    return finish(std::move(m));
  }

 private:
  static bool hasStep(const Node& n, const std::string& element) {
    if (n.type == Node::Type::Step && n.element == element) return true;
    for (const Node& c : n.children) {
      if (hasStep(c, element)) return true;
    }
    return false;
  }

  // ---------- diagnostics
  void error(const SourceLoc& loc, std::string msg) {
    for (const auto& d : diags_)
      if (d.loc.file == loc.file && d.loc.line == loc.line && d.message == msg) return;
    diags_.push_back(makeDiag(Diagnostic::Severity::Error, loc, std::move(msg)));
  }
  void warning(const SourceLoc& loc, std::string msg) {
    diags_.push_back(makeDiag(Diagnostic::Severity::Warning, loc, std::move(msg)));
  }
  [[nodiscard]] bool tooManyErrors() const { return diags_.size() > 200; }

  MissionLoadResult finish(Mission m) {
    MissionLoadResult r;
    bool errors = false;
    for (const auto& d : diags_) errors = errors || d.severity == Diagnostic::Severity::Error;
    if (!errors) {
      for (auto& w : checkTargets(m)) diags_.push_back(std::move(w));
      r.mission = std::move(m);
    }
    r.diagnostics = std::move(diags_);
    return r;
  }

  // ---------- files
  const FileCtx* addFile(const std::string& display) {
    files_.push_back(FileCtx{display, fs::path(display).parent_path()});
    return &files_.back();
  }

  const tinyxml2::XMLElement* parseDoc(const std::string& xml, const FileCtx& f) {
    if (xml.size() > opt_.max_file_bytes) {
      error({f.display, 0}, fmt::format("file is larger than {} bytes", opt_.max_file_bytes));
      return nullptr;
    }
    auto doc = std::make_unique<tinyxml2::XMLDocument>(true, tinyxml2::COLLAPSE_WHITESPACE);
    const tinyxml2::XMLError rc = doc->Parse(xml.data(), xml.size());
    if (rc == tinyxml2::XML_ELEMENT_DEPTH_EXCEEDED) {
      error({f.display, doc->ErrorLineNum()},
            fmt::format("XML nested deeper than {} levels", TINYXML2_MAX_ELEMENT_DEPTH));
      return nullptr;
    }
    if (rc != tinyxml2::XML_SUCCESS) {
      std::string what = doc->ErrorStr() != nullptr ? doc->ErrorStr() : "parse error";
      error({f.display, doc->ErrorLineNum()}, "malformed XML: " + what);
      return nullptr;
    }
    const tinyxml2::XMLElement* root = doc->RootElement();
    if (root == nullptr) {
      error({f.display, 0}, "no root element (expected <Mission>)");
      return nullptr;
    }
    docs_.push_back(std::move(doc));
    return root;
  }

  // ---------- attributes
  /// Checks attributes (and <param> children when allowed) against `decls`;
  /// `reserved` are handled by the caller. Fills `out` with the given values
  /// (defaults added when `with_defaults`). Returns false on any error.
  bool readParams(const Item& it, const std::vector<ParamDecl>& decls,
                  const std::vector<std::string>& reserved, ParamSet& out, bool allow_param_children,
                  bool with_defaults, const std::string& what_label = "") {
    const std::string label = what_label.empty() ? "<" + it.name() + ">" : what_label;
    bool ok = true;
    std::vector<std::string> expected = reserved;
    for (const auto& d : decls) expected.push_back(d.name);
    std::set<std::string> given;
    const auto setValue = [&](const std::string& name, const char* value, const SourceLoc& loc,
                              const char* how) {
      const ParamDecl* d = findDecl(decls, name);
      if (d == nullptr) {
        const std::string near = closest(name, expected);
        error(loc, fmt::format("{} {} '{}' is unknown ({}expected one of: {})", label, how, name,
                               near.empty() ? "" : "did you mean '" + near + "'? ",
                               joinNames(expected)));
        ok = false;
        return;
      }
      if (!given.insert(name).second) {
        error(loc, fmt::format("{} {} '{}' is given twice", label, how, name));
        ok = false;
        return;
      }
      try {
        ParamValue v = parseParam(*d, value);
        if (d->type == ParamType::String && isPathParam(name)) {
          v = resolvePath(name, std::get<std::string>(v), *it.file);
        }
        out.set(name, std::move(v));
      } catch (const std::exception& ex) {
        error(loc, fmt::format("{} {} {}{}", label, how, ex.what(),
                               d->unit.empty() ? "" : " (unit: " + d->unit + ")"));
        ok = false;
      }
    };
    for (const tinyxml2::XMLAttribute* a = it.e->FirstAttribute(); a != nullptr; a = a->Next()) {
      const std::string name = a->Name();
      bool is_reserved = false;
      for (const auto& r : reserved) is_reserved = is_reserved || r == name;
      if (is_reserved) continue;
      setValue(name, a->Value(), it.loc(), "attribute");
    }
    if (allow_param_children) {
      for (const auto* c = it.e->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
        if (std::string(c->Name()) != "param") continue;
        const Item pi{c, it.file};
        ParamSet pa;
        if (!readParams(pi, findLanguageElement("param")->params, {}, pa, false, false)) {
          ok = false;
          continue;
        }
        const std::string& pname = pa.text("name");
        bool is_reserved = false;
        for (const auto& r : reserved) is_reserved = is_reserved || r == pname;
        if (is_reserved && findDecl(decls, pname) == nullptr) {
          error(pi.loc(), fmt::format("{} <param> '{}' is an attribute of the element, not a "
                                      "parameter", label, pname));
          ok = false;
          continue;
        }
        setValue(pname, pa.text("value").c_str(), pi.loc(), "parameter");
      }
    }
    for (const auto& d : decls) {
      if (given.count(d.name) != 0) continue;
      if (d.required) {
        error(it.loc(), fmt::format("{} needs attribute '{}' ({}{})", label, d.name,
                                    toString(d.type), d.help.empty() ? "" : ": " + d.help));
        ok = false;
      } else if (with_defaults) {
        out.set(d.name, d.default_value);
      }
    }
    return ok;
  }

  ParamSet langParams(const Item& it, bool& ok, const std::vector<std::string>& reserved = {}) {
    ParamSet p;
    const ElementDecl* decl = findLanguageElement(it.name());
    ok = readParams(it, decl->params, reserved, p, false, true) && ok;
    return p;
  }

  std::string resolvePath(const std::string& name, const std::string& value, const FileCtx& f) {
    if (value.empty()) return value;
    const bool bare = value.find('/') == std::string::npos && value.find('.') == std::string::npos;
    if ((name == "world" || name == "vehicle") && bare) return value;  // e.g. "paper_duct"
    const fs::path p(value);
    if (p.is_absolute()) return p.lexically_normal().string();
    return (f.dir / p).lexically_normal().string();
  }

  /// Reports element children that are not allowed (only <param> if `params_ok`).
  void noChildren(const Item& it, bool params_ok) {
    for (const auto* c = it.e->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
      if (params_ok && std::string(c->Name()) == "param") continue;
      error({it.file->display, c->GetLineNum()},
            fmt::format("<{}> may not contain <{}> (expected {})", it.name(), c->Name(),
                        params_ok ? "only <param> children" : "no children"));
    }
  }

  // ---------- includes
  /// Children of `parent`, with <Include>s replaced by the included parts.
  std::vector<Item> expandChildren(const Item& parent, int depth) {
    std::vector<Item> out;
    for (const auto* c = parent.e->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
      if (tooManyErrors()) break;
      const Item it{c, parent.file};
      if (it.name() != "Include") {
        out.push_back(it);
        continue;
      }
      bool ok = true;
      (void)langParams(it, ok);
      noChildren(it, false);
      if (!ok) continue;
      if (depth + 1 > opt_.max_depth) {
        error(it.loc(), fmt::format("<Include> nested deeper than {} levels", opt_.max_depth));
        continue;
      }
      // The raw attribute: readParams already resolved `file` against this folder.
      const Item* root = openInclude(it, trim(it.e->Attribute("file")));
      if (root == nullptr) continue;
      auto inner = expandChildren(*root, depth + 1);
      include_stack_.pop_back();
      out.insert(out.end(), inner.begin(), inner.end());
    }
    return out;
  }

  const Item* openInclude(const Item& it, const std::string& file) {
    const fs::path rel(file);
    const fs::path display = (it.file->dir / rel).lexically_normal();
    std::error_code ec;
    const fs::path abs = fs::absolute(display, ec).lexically_normal();
    const fs::path canon = fs::weakly_canonical(abs, ec);
    const auto inside = [](const fs::path& x, const fs::path& root) {
      const fs::path r = x.lexically_relative(root);
      return !r.empty() && *r.begin() != ".." && !r.is_absolute();
    };
    const fs::path root_abs = dirForm(fs::absolute(root_dir_, ec));
    if (ec || !inside(abs, root_abs) || !inside(canon, root_canonical_)) {
      error(it.loc(), fmt::format("<Include> file '{}' is outside the mission's folder '{}' "
                                  "(includes may not escape it, also not through '..' or "
                                  "symbolic links)", file, root_canonical_.string()));
      return nullptr;
    }
    for (const auto& s : include_stack_) {
      if (s == canon.string()) {
        error(it.loc(), fmt::format("<Include> file '{}' includes itself (cycle)", file));
        return nullptr;
      }
    }
    std::error_code sec;
    const auto size = fs::file_size(canon, sec);
    if (sec || !fs::is_regular_file(canon)) {
      error(it.loc(), fmt::format("<Include> cannot open '{}'", display.string()));
      return nullptr;
    }
    if (size > opt_.max_file_bytes) {
      error(it.loc(), fmt::format("<Include> '{}' is larger than {} bytes", display.string(),
                                  opt_.max_file_bytes));
      return nullptr;
    }
    std::ifstream in(canon, std::ios::binary);
    std::stringstream buf;
    buf << in.rdbuf();
    const FileCtx* ctx = addFile(display.string());
    const tinyxml2::XMLElement* root = parseDoc(buf.str(), *ctx);
    if (root == nullptr) return nullptr;
    if (std::string(root->Name()) != "MissionPart") {
      error({ctx->display, root->GetLineNum()},
            fmt::format("included file's root is <{}> (expected <MissionPart>)", root->Name()));
      return nullptr;
    }
    if (root->FirstAttribute() != nullptr) {
      error({ctx->display, root->GetLineNum()},
            fmt::format("<MissionPart> attribute '{}' is unknown (expected none)",
                        root->FirstAttribute()->Name()));
    }
    include_stack_.push_back(canon.string());
    include_roots_.push_back(Item{root, ctx});
    return &include_roots_.back();
  }

  // ---------- mission
  void parseMissionElement(const Item& it, Mission& m) {
    if (it.name() != "Mission") {
      error(it.loc(), fmt::format("root element is <{}> (expected <Mission>)", it.name()));
      return;
    }
    bool ok = true;
    const ParamSet p = langParams(it, ok);
    if (ok) {
      m.name = p.text("name");
      m.step_timeout_s = p.real("step_timeout_s");
      m.stop_hover_s = p.real("stop_hover_s");
      m.identify = p.flag("identify");
    }
    if (m.name.empty()) m.name = fs::path(m.file).stem().string();
    m.root.type = Node::Type::Sequence;
    m.root.element = "Mission";
    m.root.loc = it.loc();
    bool have_targets = false, have_guards = false;
    for (const Item& c : expandChildren(it, 1)) {
      if (tooManyErrors()) break;
      const std::string n = c.name();
      if (kComponentElements.count(n) != 0) {
        parseComponentDecl(c, m);
      } else if (n == "Targets") {
        if (have_targets) error(c.loc(), "<Targets> is given twice (expected one, with several sources inside)");
        have_targets = true;
        parseTargets(c, m.targets);
      } else if (n == "Guards") {
        if (have_guards) error(c.loc(), "<Guards> is given twice");
        have_guards = true;
        parseGuards(c, m);
      } else if (n == "Procedure") {
        parseProcedure(c, m);
      } else {
        Node node;
        if (parseNode(c, 2, node)) m.root.children.push_back(std::move(node));
      }
    }
    postChecks(m);
  }

  std::optional<ComponentDecl>& slotFor(Mission& m, const std::string& n, plugin::Kind& kind) {
    if (n == "Platform") { kind = plugin::Kind::Platform; return m.platform; }
    if (n == "Controller") { kind = plugin::Kind::InteractionController; return m.controller; }
    if (n == "NdtSensor") { kind = plugin::Kind::NdtSensor; return m.ndt_sensor; }
    if (n == "Map") { kind = plugin::Kind::MapSource; return m.map; }
    kind = plugin::Kind::ApproachPlanner;
    return m.planner;
  }

  void parseComponentDecl(const Item& it, Mission& m) {
    plugin::Kind kind{};
    auto& slot = slotFor(m, it.name(), kind);
    if (kind == plugin::Kind::ApproachPlanner) planner_declared_ = true;
    if (slot) {
      error(it.loc(), fmt::format("<{}> is declared twice (first at line {})", it.name(),
                                  slot->loc.line));
      return;
    }
    if (auto d = parseComponent(it, kind)) slot = std::move(d);
  }

  std::optional<ComponentDecl> parseComponent(const Item& it, plugin::Kind kind) {
    ComponentDecl d;
    d.kind = kind;
    d.element = it.name();
    d.loc = it.loc();
    const ElementDecl* ld = findLanguageElement(it.name());
    std::vector<std::string> reserved = declNames(ld->params);
    // Language attributes (component, file) first.
    bool ok = true;
    for (const auto& decl : ld->params) {
      const char* v = it.e->Attribute(decl.name.c_str());
      if (v == nullptr) {
        error(it.loc(), fmt::format("<{}> needs attribute '{}' ({})", it.name(), decl.name,
                                    decl.help));
        ok = false;
      } else if (decl.name == kComponentAttribute) {
        d.component = trim(v);
      } else {
        d.file = resolvePath(decl.name, trim(v), *it.file);
      }
    }
    noChildren(it, true);
    if (d.component.empty()) {
      if (ok) error(it.loc(), fmt::format("<{}> attribute 'component' is empty", it.name()));
      return std::nullopt;
    }
    const plugin::ComponentInfo* info = reg_.find(kind, d.component);
    if (info == nullptr) {
      const auto names = reg_.names(kind);
      const std::string near = closest(d.component, names);
      error(it.loc(), fmt::format("<{}> component '{}' is not loaded ({}available {}s: {}; see "
                                  "`aerondt plugins`)",
                                  it.name(), d.component,
                                  near.empty() ? "" : "did you mean '" + near + "'? ",
                                  plugin::toString(kind), joinNames(names)));
      return std::nullopt;
    }
    const std::string label = fmt::format("<{} component=\"{}\">", it.name(), d.component);
    ok = readParams(it, info->params, reserved, d.params, true, true, label) && ok;
    if (!d.file.empty() && kind == plugin::Kind::MapSource && opt_.read_targets_files) {
      std::error_code ec;
      if (!fs::exists(d.file, ec)) {
        error(it.loc(), fmt::format("<Map> file '{}' does not exist", d.file));
        ok = false;
      }
    }
    if (!ok) return std::nullopt;
    return d;
  }

  // ---------- targets
  void parseTargets(const Item& it, TargetsDecl& t) {
    bool ok = true;
    t.loc = it.loc();
    const ParamSet p = langParams(it, ok);
    if (ok) {
      t.max_inclination_deg = p.real("max_inclination_deg");
      t.check_feasibility = p.flag("feasibility");
      t.cage_margin_m = p.real("cage_margin_m");
      t.probe_compression_m = p.real("probe_compression_m");
    }
    std::set<std::string> ids;
    for (const Item& c : expandChildren(it, 2)) {
      const std::string n = c.name();
      if (n == "Target") {
        bool tok = true;
        const ParamSet tp = langParams(c, tok);
        noChildren(c, false);
        if (!tok) continue;
        Target tg;
        tg.id = tp.text("id");
        tg.position = tp.vec3("position");
        const Eigen::Vector3d nrm = tp.vec3("normal");
        if (nrm.norm() < 1e-9) {
          error(c.loc(), fmt::format("<Target id=\"{}\"> normal is zero (expected a direction)",
                                     tg.id));
          continue;
        }
        tg.normal = nrm.normalized();
        const std::string s = tp.text("surface");
        tg.surface = s == "plane" ? SurfaceType::Plane
                     : s == "cylinder" ? SurfaceType::Cylinder : SurfaceType::Unknown;
        tg.radius_m = tp.real("radius_m");
        tg.axis = tp.vec3("axis");
        tg.source = "inline";
        addTarget(t, ids, std::move(tg), c.loc());
      } else if (n == "TargetsFile") {
        bool tok = true;
        const ParamSet tp = langParams(c, tok);
        noChildren(c, false);
        if (!tok || !opt_.read_targets_files) continue;
        const std::string file = tp.text("file");
        try {
          for (auto& tg : readTargetsFile(file)) {
            if (tg.source.empty() || tg.source == "inline") tg.source = "file";
            addTarget(t, ids, std::move(tg), c.loc());
          }
        } catch (const std::exception& ex) {
          error(c.loc(), fmt::format("<TargetsFile> cannot be read: {}", ex.what()));
        }
      } else if (n == "Extractor" || n == "Extract") {
        if (extractor_line_ > 0) {
          error(c.loc(), fmt::format("<{}> is declared twice (an extractor is already declared "
                                     "at line {}; give one <Extract> with several <Region>s)",
                                     n, extractor_line_));
          continue;
        }
        extractor_line_ = c.e->GetLineNum();
        if (n == "Extract") {
          parseExtract(c, t);
        } else if (auto d = parseComponent(c, plugin::Kind::TargetExtractor)) {
          t.extractor = std::move(d);
        }
      } else {
        const std::vector<std::string> known = {"Target", "TargetsFile", "Extract", "Extractor"};
        const std::string near = closest(n, known);
        error(c.loc(), fmt::format("<{}> is not allowed in <Targets> ({}expected one of: {})", n,
                                   near.empty() ? "" : "did you mean <" + near + ">? ",
                                   joinNames(known)));
      }
    }
  }

  /// <Extract [component] [seed] [id_prefix] [cml_file] component params...>
  ///   <Region .../> <Exclude .../> <param .../>
  void parseExtract(const Item& it, TargetsDecl& t) {
    const ElementDecl* ld = findLanguageElement("Extract");
    const std::vector<std::string> reserved = declNames(ld->params);
    // The language's own attributes first (component defaults to surface_targets).
    ParamSet own;
    bool ok = true;
    for (const auto& decl : ld->params) {
      const char* v = it.e->Attribute(decl.name.c_str());
      if (v == nullptr) {
        own.set(decl.name, decl.default_value);
        continue;
      }
      try {
        ParamValue pv = parseParam(decl, trim(v));
        if (decl.type == ParamType::String && isPathParam(decl.name))
          pv = resolvePath(decl.name, std::get<std::string>(pv), *it.file);
        own.set(decl.name, std::move(pv));
      } catch (const std::exception& ex) {
        error(it.loc(), fmt::format("<Extract> attribute {}", ex.what()));
        ok = false;
      }
    }
    ExtractSelection sel;
    sel.loc = it.loc();
    ComponentDecl d;
    d.kind = plugin::Kind::TargetExtractor;
    d.element = "Extract";
    d.loc = it.loc();
    const char* comp = it.e->Attribute(kComponentAttribute);
    d.component = comp != nullptr ? trim(comp) : std::string("surface_targets");
    if (ok) {
      sel.seed = static_cast<unsigned>(own.integer("seed"));
      sel.id_prefix = own.text("id_prefix");
      sel.feasible_only = own.flag("feasible_only");
    }
    const plugin::ComponentInfo* info = reg_.find(plugin::Kind::TargetExtractor, d.component);
    if (info == nullptr) {
      const auto names = reg_.names(plugin::Kind::TargetExtractor);
      const std::string near = closest(d.component, names);
      error(it.loc(), fmt::format("<Extract> component '{}' is not loaded ({}available "
                                  "TargetExtractors: {}; see `aerondt plugins`)",
                                  d.component, near.empty() ? "" : "did you mean '" + near + "'? ",
                                  joinNames(names)));
      return;
    }
    const std::string label = fmt::format("<Extract component=\"{}\">", d.component);
    ok = readParams(it, info->params, reserved, d.params, true, true, label) && ok;
    const std::string cml = ok ? own.text("cml_file") : std::string();
    if (!cml.empty()) {
      if (findDecl(info->params, "cml_csv") == nullptr) {
        error(it.loc(), fmt::format("{} attribute cml_file=\"{}\": the component takes no CML "
                                    "list (it has no parameter 'cml_csv')", label,
                                    it.e->Attribute("cml_file")));
        ok = false;
      } else if (it.e->Attribute("cml_csv") != nullptr) {
        error(it.loc(), fmt::format("{} gives both cml_file and cml_csv (expected one: cml_file, "
                                    "relative to the mission)", label));
        ok = false;
      } else {
        std::error_code ec;
        if (opt_.read_targets_files && !fs::exists(cml, ec)) {
          error(it.loc(), fmt::format("{} attribute cml_file=\"{}\": file '{}' does not exist",
                                      label, it.e->Attribute("cml_file"), cml));
          ok = false;
        }
        d.params.set("cml_csv", cml);
        if (it.e->Attribute("surface_targets") == nullptr && findDecl(info->params, "surface_targets"))
          d.params.set("surface_targets", false);
      }
    }
    // Children: <Region>, <Exclude>, <param> (read above).
    std::set<std::string> names;
    for (const Item& c : expandChildren(it, 3)) {
      const std::string n = c.name();
      if (n == "param") continue;
      if (n != "Region" && n != "Exclude") {
        const std::vector<std::string> known = {"Region", "Exclude", "param"};
        const std::string near = closest(n, known);
        error(c.loc(), fmt::format("<{}> is not allowed in <Extract> ({}expected one of: {})", n,
                                   near.empty() ? "" : "did you mean <" + near + ">? ",
                                   joinNames(known)));
        ok = false;
        continue;
      }
      bool rok = true;
      const ParamSet p = langParams(c, rok);
      noChildren(c, false);
      if (!rok) {
        ok = false;
        continue;
      }
      ExtractRegion r;
      r.exclude = n == "Exclude";
      r.loc = c.loc();
      r.min = p.vec3("min");
      r.max = p.vec3("max");
      const auto attr = [&](const char* a) {
        const char* v = c.e->Attribute(a);
        return v == nullptr ? std::string() : std::string(v);
      };
      const auto bad = [&](const std::string& msg) {
        error(c.loc(), fmt::format("<{}{}> {}", n, r.name.empty() ? "" : " name=\"" + r.name + "\"",
                                   msg));
        ok = false;
      };
      if (!r.exclude) r.name = p.text("name");
      if ((r.min.array() >= r.max.array()).any()) {
        bad(fmt::format("min=\"{}\" must be smaller than max=\"{}\" on every axis", attr("min"),
                        attr("max")));
      }
      if (!r.exclude) {
        const bool name_ok = !r.name.empty() &&
                             std::all_of(r.name.begin(), r.name.end(), [](char ch) {
                               return std::isalnum(static_cast<unsigned char>(ch)) != 0 ||
                                      ch == '_' || ch == '-';
                             });
        if (!name_ok) {
          bad(fmt::format("attribute name=\"{}\" is not a valid region name (expected letters, "
                          "digits, '_' and '-', not empty)", r.name));
        } else if (!names.insert(r.name).second) {
          bad(fmt::format("attribute name=\"{}\" is used by another <Region> (expected unique "
                          "names: they prefix the target ids)", r.name));
        }
        r.surface = p.text("surface");
        r.min_radius_m = p.real("min_radius_m");
        r.max_radius_m = p.real("max_radius_m");
        if (r.min_radius_m > r.max_radius_m) {
          bad(fmt::format("min_radius_m=\"{}\" is larger than max_radius_m=\"{}\"",
                          attr("min_radius_m"), attr("max_radius_m")));
        }
        if (r.surface != "cylinder" && (c.e->Attribute("min_radius_m") != nullptr ||
                                        c.e->Attribute("max_radius_m") != nullptr)) {
          bad(fmt::format("min_radius_m/max_radius_m select cylinders only (expected "
                          "surface=\"cylinder\", got surface=\"{}\")", r.surface));
        }
        r.facing = p.vec3("facing");
        r.max_facing_deg = p.real("max_facing_deg");
        if (c.e->Attribute("max_facing_deg") != nullptr && r.facing.norm() < 1e-9) {
          bad(fmt::format("max_facing_deg=\"{}\" needs a facing direction (expected facing=\"x y "
                          "z\", not zero)", attr("max_facing_deg")));
        }
        r.seat_facing = p.flag("seat_facing");
        if (r.seat_facing && (r.surface != "cylinder" || r.facing.norm() < 1e-9)) {
          bad(fmt::format("seat_facing=\"{}\" needs surface=\"cylinder\" and a facing "
                          "direction (got surface=\"{}\", facing=\"{}\")", attr("seat_facing"),
                          r.surface, attr("facing")));
        }
        r.count = static_cast<int>(p.integer("count"));
        r.spacing_m = p.real("spacing_m");
        r.material = p.text("material");
        r.thickness_mm = p.real("thickness_mm");
        r.magnetic = p.flag("magnetic");
      }
      sel.regions.push_back(std::move(r));
    }
    if (!ok) return;
    t.extractor = std::move(d);
    t.extract = std::move(sel);
  }

  void addTarget(TargetsDecl& t, std::set<std::string>& ids, Target tg, const SourceLoc& loc) {
    if (!ids.insert(tg.id).second) {
      error(loc, fmt::format("target id '{}' is used twice (ids must be unique)", tg.id));
      return;
    }
    t.listed.push_back(std::move(tg));
    t.listed_locs.push_back(loc);
  }

  // ---------- guards
  void parseGuards(const Item& it, Mission& m) {
    bool ok = true;
    (void)langParams(it, ok);
    for (const Item& c : expandChildren(it, 2)) {
      const std::string n = c.name();
      static const std::map<std::string, GuardDecl::Type> kTypes = {
          {"Geofence", GuardDecl::Type::Geofence}, {"MinClearance", GuardDecl::Type::MinClearance},
          {"MaxForce", GuardDecl::Type::MaxForce}, {"Battery", GuardDecl::Type::Battery},
          {"TimeBudget", GuardDecl::Type::TimeBudget}};
      auto t = kTypes.find(n);
      if (t == kTypes.end()) {
        std::vector<std::string> known;
        for (const auto& [k, v] : kTypes) known.push_back(k);
        const std::string near = closest(n, known);
        error(c.loc(), fmt::format("<{}> is not allowed in <Guards> ({}expected one of: {})", n,
                                   near.empty() ? "" : "did you mean <" + near + ">? ",
                                   joinNames(known)));
        continue;
      }
      bool gok = true;
      const ParamSet p = langParams(c, gok);
      noChildren(c, false);
      if (!gok) continue;
      GuardDecl g;
      g.type = t->second;
      g.element = n;
      g.loc = c.loc();
      g.action = p.text("action") == "back_off" ? BreachAction::BackOff : BreachAction::ReturnHome;
      switch (g.type) {
        case GuardDecl::Type::Geofence:
          g.min = p.vec3("min");
          g.max = p.vec3("max");
          if ((g.min.array() >= g.max.array()).any()) {
            error(c.loc(), "<Geofence> min must be smaller than max on every axis");
            continue;
          }
          break;
        case GuardDecl::Type::MinClearance:
          g.value = p.real("distance_m");
          g.exempt_steps = splitComma(p.text("exempt_steps"));
          for (const auto& s : g.exempt_steps) {
            if (reg_.find<MissionStep>(s) == nullptr) {
              warning(c.loc(), fmt::format("<MinClearance> exempt step '{}' is not a known step", s));
            }
          }
          if (!m.planner) pending_clearance_loc_ = c.loc();
          break;
        case GuardDecl::Type::MaxForce: g.value = p.real("force_n"); break;
        case GuardDecl::Type::Battery: g.value = p.real("min_fraction"); break;
        case GuardDecl::Type::TimeBudget: g.value = p.real("max_s"); break;
      }
      m.guards.push_back(std::move(g));
    }
  }

  // ---------- tree
  void parseProcedure(const Item& it, Mission& m) {
    bool ok = true;
    const ParamSet p = langParams(it, ok);
    if (!ok) return;
    const std::string name = p.text("name");
    Node body;
    body.type = Node::Type::Sequence;
    body.element = "Procedure";
    body.loc = it.loc();
    body.procedure = name;
    parseChildren(it, 2, body);
    if (m.procedures.count(name) != 0) {
      error(it.loc(), fmt::format("<Procedure> '{}' is defined twice (first at {}:{})", name,
                                  m.procedures[name].loc.file, m.procedures[name].loc.line));
      return;
    }
    m.procedures.emplace(name, std::move(body));
  }

  void parseChildren(const Item& it, int depth, Node& node) {
    for (const Item& c : expandChildren(it, depth)) {
      Node child;
      if (parseNode(c, depth + 1, child)) node.children.push_back(std::move(child));
    }
    if (node.children.empty()) {
      error(it.loc(), fmt::format("<{}> is empty (expected at least one step or control-flow "
                                  "element inside)", it.name()));
    }
  }

  bool parseNode(const Item& it, int depth, Node& node) {
    if (tooManyErrors()) return false;
    const std::string n = it.name();
    node.element = n;
    node.loc = it.loc();
    if (depth > opt_.max_depth) {
      error(it.loc(), fmt::format("<{}> is nested deeper than {} levels", n, opt_.max_depth));
      return false;
    }
    if (kControlElements.count(n) != 0) {
      bool ok = true;
      const ParamSet p = langParams(it, ok);
      if (n == "Call") {
        node.type = Node::Type::Call;
        noChildren(it, false);
        if (ok) node.procedure = p.text("procedure");
        return ok;
      }
      if (n == "Sequence") node.type = Node::Type::Sequence;
      if (n == "Fallback") node.type = Node::Type::Fallback;
      if (n == "Retry") {
        node.type = Node::Type::Retry;
        if (ok) node.attempts = static_cast<int>(p.integer("attempts"));
      }
      if (n == "Timeout") {
        node.type = Node::Type::Timeout;
        if (ok) node.seconds = p.real("seconds");
      }
      if (n == "ForEachTarget") {
        node.type = Node::Type::ForEachTarget;
        if (ok) {
          const std::string o = p.text("order");
          node.order = o == "nearest" ? TargetOrder::Nearest
                       : o == "optimized" ? TargetOrder::Optimized : TargetOrder::AsListed;
          const std::string f = p.text("on_failure");
          node.on_failure = f == "abort" ? FailurePolicy::Abort
                            : f == "retry" ? FailurePolicy::Retry : FailurePolicy::Skip;
          node.attempts = f == "retry" ? static_cast<int>(p.integer("attempts")) : 1;
          node.sorties.enabled = p.flag("sorties");
          node.sorties.reserve_fraction = p.real("reserve_fraction");
          node.sorties.endurance_min = p.real("endurance_min");
          node.sorties.target_s = p.real("target_s");
          node.sorties.cruise_mps = p.real("cruise_mps");
          node.sorties.pause_s = p.real("battery_swap_s");
          if (f != "retry" && it.e->Attribute("attempts") != nullptr) {
            warning(it.loc(), "<ForEachTarget> attempts is only used with on_failure=\"retry\"");
          }
        }
      }
      parseChildren(it, depth, node);
      return ok;
    }
    if (const plugin::ComponentInfo* info = reg_.find<MissionStep>(n)) {
      node.type = Node::Type::Step;
      noChildren(it, true);
      return readParams(it, info->params, {}, node.params, true, false);
    }
    if (findLanguageElement(n) != nullptr) {
      error(it.loc(), fmt::format("<{}> is not allowed here ({})", n,
                                  n == "Include" || n == "param" ? "misplaced"
                                                                 : "only directly under <Mission>"));
      return false;
    }
    std::vector<std::string> known(kControlElements.begin(), kControlElements.end());
    known.insert(known.end(), step_names_.begin(), step_names_.end());
    const std::string near = closest(n, known);
    error(it.loc(), fmt::format("<{}> is not a known element ({}expected a step: {}; or control "
                                "flow: {})",
                                n, near.empty() ? "" : "did you mean <" + near + ">? ",
                                joinNames(step_names_),
                                joinNames({kControlElements.begin(), kControlElements.end()})));
    return false;
  }

  // ---------- whole-mission checks
  void walk(const Node& node, const Mission& m, bool in_foreach, int depth,
            std::vector<std::string>& calls, bool& has_foreach) {
    if (depth > opt_.max_depth) {
      error(node.loc, fmt::format("<{}> is nested deeper than {} levels (counting calls)",
                                  node.element, opt_.max_depth));
      return;
    }
    if (node.type == Node::Type::ForEachTarget) {
      has_foreach = true;
      if (in_foreach) error(node.loc, "<ForEachTarget> inside another <ForEachTarget> is not allowed");
      in_foreach = true;
    }
    if (node.type == Node::Type::Call) {
      auto p = m.procedures.find(node.procedure);
      if (p == m.procedures.end()) {
        std::vector<std::string> names;
        for (const auto& [k, v] : m.procedures) names.push_back(k);
        error(node.loc, fmt::format("<Call> procedure '{}' is not defined (defined: {})",
                                    node.procedure, joinNames(names)));
        return;
      }
      for (const auto& c : calls) {
        if (c == node.procedure) {
          error(node.loc, fmt::format("<Call> procedure '{}' calls itself (recursion is not "
                                      "allowed)", node.procedure));
          return;
        }
      }
      called_.insert(node.procedure);
      calls.push_back(node.procedure);
      walk(p->second, m, in_foreach, depth + 1, calls, has_foreach);
      calls.pop_back();
      return;
    }
    for (const auto& c : node.children) walk(c, m, in_foreach, depth + 1, calls, has_foreach);
  }

  void postChecks(Mission& m) {
    std::vector<std::string> calls;
    bool has_foreach = false;
    walk(m.root, m, false, 1, calls, has_foreach);
    for (const auto& [name, body] : m.procedures) {
      std::vector<std::string> pc{name};
      bool dummy = false;
      walk(body, m, false, 2, pc, dummy);
    }
    for (const auto& [name, body] : m.procedures) {
      if (called_.count(name) == 0) {
        warning(body.loc, fmt::format("<Procedure> '{}' is never called", name));
      }
    }
    const SourceLoc mloc{m.file, m.root.loc.line};
    if (!m.platform) error(mloc, "<Mission> declares no <Platform> (expected e.g. <Platform component=\"sim\" .../>)");
    if (!m.controller) error(mloc, "<Mission> declares no <Controller> (expected e.g. <Controller component=\"admittance\"/>)");
    if (pending_clearance_loc_ && !m.planner && !planner_declared_) {
      error(*pending_clearance_loc_, "<MinClearance> needs a <Planner> (its clearance() is used)");
    }
    if (m.targets.extractor && !m.map) {
      error(m.targets.extractor->loc, fmt::format("<{}> needs a <Map> to extract targets from",
                                                  m.targets.extractor->element));
    }
    const bool has_targets = !m.targets.listed.empty() || m.targets.extractor.has_value();
    // (An <Extract> or <Extractor> with errors of its own is not "no targets".)
    if (has_foreach && !has_targets && extractor_line_ == 0 && opt_.read_targets_files) {
      error(mloc, "<ForEachTarget> is used but the mission declares no targets (expected <Targets>)");
    }
    if (!has_foreach && has_targets) {
      warning(m.targets.loc, "targets are declared but no <ForEachTarget> visits them");
    }
    if (m.root.children.empty()) error(mloc, "<Mission> has no steps (expected a tree, e.g. <ForEachTarget>)");
  }

  const plugin::Registry& reg_;
  LoadOptions opt_;
  std::vector<std::string> step_names_;
  std::vector<Diagnostic> diags_;
  std::deque<FileCtx> files_;
  std::deque<std::unique_ptr<tinyxml2::XMLDocument>> docs_;
  std::deque<Item> include_roots_;
  std::vector<std::string> include_stack_;
  fs::path root_dir_;
  fs::path root_canonical_;
  std::set<std::string> called_;
  std::optional<SourceLoc> pending_clearance_loc_;
  bool planner_declared_ = false;  ///< even if its component failed to load
  int extractor_line_ = 0;         ///< line of the <Extract> or <Extractor>
};

}  // namespace

MissionLoadResult parseMission(const std::string& xml, const std::string& path,
                               const plugin::Registry& registry, const LoadOptions& options) {
  try {
    Parser p(registry, options);
    return p.parseTop(xml, path);
  } catch (const std::exception& ex) {  // defensive: bad input must never escape as a crash
    MissionLoadResult r;
    r.diagnostics.push_back(makeDiag(Diagnostic::Severity::Error, {path, 0},
                                     std::string("internal error while loading: ") + ex.what()));
    return r;
  }
}

MissionLoadResult loadMission(const std::string& path, const plugin::Registry& registry,
                              const LoadOptions& options) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    MissionLoadResult r;
    r.diagnostics.push_back(
        makeDiag(Diagnostic::Severity::Error, {path, 0}, "cannot open mission file"));
    return r;
  }
  const auto size = fs::file_size(path, ec);
  if (ec || size > options.max_file_bytes) {
    MissionLoadResult r;
    r.diagnostics.push_back(
        makeDiag(Diagnostic::Severity::Error, {path, 0},
                 fmt::format("mission file is larger than {} bytes", options.max_file_bytes)));
    return r;
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  return parseMission(buf.str(), path, registry, options);
}

Status checkInspectable(const Mission& m, const Target& t) {
  if (auto f = t.metadata.find("ferromagnetic"); f != t.metadata.end() && f->second == "false") {
    auto mat = t.metadata.find("material");
    return Status::invalidGoal(fmt::format(
        "not ferromagnetic{}: the magnetic hood cannot hold on it",
        mat == t.metadata.end() ? std::string() : " (material '" + mat->second + "')"));
  }
  for (const auto& g : m.guards) {
    if (g.type != GuardDecl::Type::Geofence) continue;
    if ((t.position.array() < g.min.array()).any() || (t.position.array() > g.max.array()).any()) {
      return Status::invalidGoal(
          fmt::format("outside the geofence [{:.2f} {:.2f} {:.2f}]..[{:.2f} {:.2f} {:.2f}]",
                      g.min.x(), g.min.y(), g.min.z(), g.max.x(), g.max.y(), g.max.z()));
    }
  }
  const double elevation_deg =
      std::asin(std::min(1.0, std::abs(t.normal.normalized().z()))) * 180.0 / M_PI;
  if (elevation_deg > m.targets.max_inclination_deg + 1e-9) {
    return Status::invalidGoal(
        fmt::format("normal inclination {:.1f} deg is beyond the probe's "
                    "reach (max_inclination_deg = {:g})",
                    elevation_deg, m.targets.max_inclination_deg));
  }
  return {};
}

std::vector<Diagnostic> checkTargets(const Mission& m) {
  std::vector<Diagnostic> out;
  for (std::size_t i = 0; i < m.targets.listed.size(); ++i) {
    const Target& t = m.targets.listed[i];
    if (const Status why = checkInspectable(m, t); !why.ok()) {
      const SourceLoc loc = i < m.targets.listed_locs.size() ? m.targets.listed_locs[i] : SourceLoc{};
      out.push_back(
          makeDiag(Diagnostic::Severity::Warning, loc,
                   fmt::format("target '{}' cannot be inspected: {}", t.id, why.reason())));
    }
  }
  return out;
}

}  // namespace aerondt::mission
