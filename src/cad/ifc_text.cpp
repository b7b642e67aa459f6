// A small reader of the STEP physical file format (ISO 10303-21) for the handful of IFC entities
// ifc_text.hpp needs: placements, units, the project and the storeys. Not a general IFC reader.
#include "plumbline/cad/ifc_text.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>
#include <unordered_map>
#include <variant>
#include <vector>

namespace plumbline {
namespace {

struct Value;
using List = std::vector<Value>;
struct Ref {
  long long id;
};
struct EnumValue {
  std::string name;
};
struct Typed {  // IFCLENGTHMEASURE(0.3048)
  std::string type;
  std::shared_ptr<List> args;
};
struct Value {
  std::variant<std::monostate, Ref, double, std::string, EnumValue, List, Typed> v;
};

struct Entity {
  std::string type;
  List args;
};

class Parser {
 public:
  explicit Parser(const std::string& s) : s_(s) {}

  // Parses `NAME(args)` at the cursor.
  bool Record(Entity& e) {
    Skip();
    e.type = Word();
    if (e.type.empty()) return false;
    Skip();
    if (!Eat('(')) return false;
    return Args(e.args, ')');
  }

  bool Args(List& out, char close) {
    // Lists nest by recursion: without a limit, a damaged file of nested parentheses overflows
    // the stack (found by fuzz_ifc_text, 2026-12-22). Real exports nest a few levels.
    if (depth_ >= kMaxDepth) return false;
    ++depth_;
    const bool ok = ArgsInside(out, close);
    --depth_;
    return ok;
  }

 private:
  static constexpr int kMaxDepth = 64;

  bool ArgsInside(List& out, char close) {
    Skip();
    if (Eat(close)) return true;
    for (;;) {
      Value v;
      if (!Item(v)) return false;
      out.push_back(std::move(v));
      Skip();
      if (Eat(close)) return true;
      if (!Eat(',')) return false;
    }
  }

  bool Item(Value& v) {
    Skip();
    if (i_ >= s_.size()) return false;
    const char c = s_[i_];
    if (c == '$' || c == '*') return ++i_, true;
    if (c == '#') {
      ++i_;
      v.v = Ref{std::strtoll(s_.c_str() + i_, nullptr, 10)};
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
      return true;
    }
    if (c == '\'') return String(v);
    if (c == '.') {
      const std::size_t end = s_.find('.', i_ + 1);
      if (end == std::string::npos) return false;
      v.v = EnumValue{s_.substr(i_ + 1, end - i_ - 1)};
      i_ = end + 1;
      return true;
    }
    if (c == '(') {
      ++i_;
      List list;
      if (!Args(list, ')')) return false;
      v.v = std::move(list);
      return true;
    }
    if (std::isalpha(static_cast<unsigned char>(c))) {
      Typed t{Word(), std::make_shared<List>()};
      Skip();
      if (!Eat('(') || !Args(*t.args, ')')) return false;
      v.v = std::move(t);
      return true;
    }
    char* end = nullptr;
    const double d = std::strtod(s_.c_str() + i_, &end);
    if (end == s_.c_str() + i_) return false;
    i_ = end - s_.c_str();
    v.v = d;
    return true;
  }

  bool String(Value& v) {
    std::string out;
    for (++i_; i_ < s_.size(); ++i_) {
      if (s_[i_] != '\'') {
        out += s_[i_];
      } else if (i_ + 1 < s_.size() && s_[i_ + 1] == '\'') {
        out += '\'';
        ++i_;
      } else {
        ++i_;
        v.v = std::move(out);
        return true;
      }
    }
    return false;
  }

  std::string Word() {
    const std::size_t start = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_'))
      ++i_;
    return s_.substr(start, i_ - start);
  }
  void Skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool Eat(char c) {
    if (i_ < s_.size() && s_[i_] == c) return ++i_, true;
    return false;
  }

  const std::string& s_;
  std::size_t i_ = 0;
  int depth_ = 0;  // lists open at the cursor
};

// Splits the DATA section into `#id = RECORD;` statements, honouring quoted strings.
Result<std::unordered_map<long long, Entity>> ReadEntities(const std::string& text,
                                                           const std::string& source) {
  if (text.rfind("ISO-10303-21;", 0) != 0 && text.find("ISO-10303-21;") > 64)
    return Error{source + " is not an IFC file in STEP format (no ISO-10303-21 header)"};
  const std::size_t data = text.find("DATA;");
  if (data == std::string::npos) return Error{source + " has no DATA section"};
  std::unordered_map<long long, Entity> entities;
  std::string statement;
  bool in_string = false;
  for (std::size_t i = data + 5; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\'') in_string = !in_string;
    if (c != ';' || in_string) {
      statement += c;
      continue;
    }
    const std::size_t hash = statement.find('#');
    const std::size_t eq = statement.find('=');
    if (statement.find("ENDSEC") != std::string::npos && hash == std::string::npos) break;
    if (hash != std::string::npos && eq != std::string::npos && hash < eq) {
      const long long id = std::strtoll(statement.c_str() + hash + 1, nullptr, 10);
      const std::string record = statement.substr(eq + 1);
      Entity e;
      if (!Parser(record).Record(e))
        return Error{source + ": entity #" + std::to_string(id) + " cannot be read"};
      entities.emplace(id, std::move(e));
    }
    statement.clear();
  }
  return entities;
}

}  // namespace

namespace {

class Resolver {
 public:
  Resolver(const std::unordered_map<long long, Entity>& entities, std::string source)
      : e_(entities), source_(std::move(source)) {}

  const Entity* Get(const Value& v, const char* type = nullptr) const {
    const Ref* r = std::get_if<Ref>(&v.v);
    if (!r) return nullptr;
    const auto it = e_.find(r->id);
    if (it == e_.end() || (type && it->second.type != type)) return nullptr;
    return &it->second;
  }
  static const Value* Arg(const Entity& e, std::size_t i) {
    return i < e.args.size() ? &e.args[i] : nullptr;
  }
  static std::string Str(const Value* v) {
    const std::string* s = v ? std::get_if<std::string>(&v->v) : nullptr;
    return s ? *s : std::string();
  }
  static std::string Enum(const Value* v) {
    const EnumValue* s = v ? std::get_if<EnumValue>(&v->v) : nullptr;
    return s ? s->name : std::string();
  }
  static double Number(const Value* v, double fallback) {
    if (!v) return fallback;
    if (const double* d = std::get_if<double>(&v->v)) return *d;
    if (const Typed* t = std::get_if<Typed>(&v->v); t && !t->args->empty())
      return Number(&t->args->front(), fallback);
    return fallback;
  }

  // A CARTESIANPOINT or DIRECTION's coordinates (2D ones with z = 0).
  std::optional<Eigen::Vector3d> Triple(const Value* v, const char* type) const {
    const Entity* e = v ? Get(*v, type) : nullptr;
    const List* l = e && !e->args.empty() ? std::get_if<List>(&e->args[0].v) : nullptr;
    if (!l || l->size() < 2) return std::nullopt;
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < std::min<std::size_t>(3, l->size()); ++i)
      p[i] = Number(&(*l)[i], std::nan(""));
    if (!p.allFinite()) return std::nullopt;
    return p;
  }

  // IfcAxis2Placement3D (or 2D): location, Z axis, X reference direction (IFC's defaults).
  std::optional<Eigen::Isometry3d> Axis2(const Value& v, double metres) const {
    const Entity* e = Get(v);
    if (!e || (e->type != "IFCAXIS2PLACEMENT3D" && e->type != "IFCAXIS2PLACEMENT2D"))
      return std::nullopt;
    const bool three = e->type == "IFCAXIS2PLACEMENT3D";
    const auto location = Triple(Arg(*e, 0), "IFCCARTESIANPOINT");
    if (!location) return std::nullopt;
    Eigen::Vector3d z = Eigen::Vector3d::UnitZ(), x = Eigen::Vector3d::UnitX();
    if (three) {
      if (auto a = Triple(Arg(*e, 1), "IFCDIRECTION"); a && a->norm() > 0) z = a->normalized();
      if (auto r = Triple(Arg(*e, 2), "IFCDIRECTION"); r && r->norm() > 0) x = *r;
    } else if (auto r = Triple(Arg(*e, 1), "IFCDIRECTION"); r && r->norm() > 0) {
      x = *r;
    }
    x -= x.dot(z) * z;
    if (x.norm() < 1e-12) x = z.unitOrthogonal();
    x.normalize();
    Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
    m.linear() << x, z.cross(x), z;
    m.translation() = *location * metres;
    return m;
  }

  // An IfcLocalPlacement composed down to the world; memoised, cycles refused.
  std::optional<Eigen::Isometry3d> Placement(const Value& v, double metres, int depth = 0) {
    const Ref* r = std::get_if<Ref>(&v.v);
    if (!r || depth > 64) return std::nullopt;
    if (auto it = placements_.find(r->id); it != placements_.end()) return it->second;
    const Entity* e = Get(v, "IFCLOCALPLACEMENT");
    if (!e || e->args.size() < 2) return std::nullopt;
    std::optional<Eigen::Isometry3d> world_from_parent = Eigen::Isometry3d::Identity();
    if (std::holds_alternative<Ref>(e->args[0].v))
      world_from_parent = Placement(e->args[0], metres, depth + 1);
    const auto parent_from_local = Axis2(e->args[1], metres);
    std::optional<Eigen::Isometry3d> out;
    if (world_from_parent && parent_from_local) out = *world_from_parent * *parent_from_local;
    placements_[r->id] = out;
    return out;
  }

  // The length unit's metres: IfcSIUnit with its prefix, or an IfcConversionBasedUnit.
  std::optional<double> UnitMetres(const Entity& unit, std::string* name) const {
    static const std::map<std::string, double> prefix = {
        {"", 1},       {"MILLI", 1e-3}, {"CENTI", 1e-2}, {"DECI", 1e-1},
        {"DECA", 1e1}, {"HECTO", 1e2},  {"KILO", 1e3},   {"MICRO", 1e-6}};
    if (unit.type == "IFCSIUNIT") {
      const std::string p = Enum(Arg(unit, 2)), n = Enum(Arg(unit, 3));
      if (n != "METRE" || !prefix.count(p)) return std::nullopt;
      *name = p.empty() ? n : p + " " + n;
      return prefix.at(p);
    }
    if (unit.type == "IFCCONVERSIONBASEDUNIT") {
      const Entity* measure = Get(*Arg(unit, 3), "IFCMEASUREWITHUNIT");
      if (!measure || measure->args.size() < 2) return std::nullopt;
      const Entity* base = Get(measure->args[1]);
      std::string base_name;
      const auto base_metres = base ? UnitMetres(*base, &base_name) : std::nullopt;
      const double factor = Number(&measure->args[0], std::nan(""));
      if (!base_metres || !std::isfinite(factor) || factor <= 0) return std::nullopt;
      *name = Str(Arg(unit, 2));
      return factor * *base_metres;
    }
    return std::nullopt;
  }

  const std::unordered_map<long long, Entity>& entities() const { return e_; }

 private:
  const std::unordered_map<long long, Entity>& e_;
  std::string source_;
  std::unordered_map<long long, std::optional<Eigen::Isometry3d>> placements_;
};

bool IsLengthUnit(const Entity& e) { return Resolver::Enum(Resolver::Arg(e, 1)) == "LENGTHUNIT"; }

}  // namespace

Result<IfcTextFacts> ParseIfcText(const std::string& text, const std::string& source) {
  auto entities = ReadEntities(text, source);
  if (!entities) return entities.error();
  Resolver r(*entities, source);
  IfcTextFacts facts;
  bool unit_found = false;
  for (const auto& [id, e] : *entities) {
    if (e.type == "IFCPROJECT") facts.project_guid = Resolver::Str(Resolver::Arg(e, 0));
    if (e.type != "IFCUNITASSIGNMENT" || e.args.empty()) continue;
    const List* units = std::get_if<List>(&e.args[0].v);
    for (const Value& u : units ? *units : List{}) {
      const Entity* unit = r.Get(u);
      if (!unit || !IsLengthUnit(*unit)) continue;
      const auto metres = r.UnitMetres(*unit, &facts.length_unit);
      if (!metres)
        return Error{source + ": the length unit (#" + std::to_string(std::get<Ref>(u.v).id) +
                     ") is not one plumbline reads"};
      facts.metres_per_unit = *metres;
      unit_found = true;
    }
  }
  if (!unit_found) facts.length_unit = "METRE (no IfcUnitAssignment length unit; assumed)";
  const double metres = facts.metres_per_unit;
  std::map<long long, std::string> storey_names;
  for (const auto& [id, e] : *entities) {
    if (e.args.size() < 6 || !std::holds_alternative<Ref>(e.args[5].v)) continue;
    const std::string guid = Resolver::Str(Resolver::Arg(e, 0));
    if (guid.size() != 22 || !r.Get(e.args[5], "IFCLOCALPLACEMENT")) continue;
    IfcProduct p;
    p.type = e.type;
    p.name = Resolver::Str(Resolver::Arg(e, 2));
    if (auto m = r.Placement(e.args[5], metres)) p.world_from_product = *m, p.placed = true;
    if (e.type == "IFCBUILDINGSTOREY") {
      facts.storeys.push_back({guid, p.name, Resolver::Number(Resolver::Arg(e, 9), 0) * metres});
      storey_names[id] = p.name;
    }
    facts.products.emplace(guid, std::move(p));
  }
  for (const auto& [id, e] : *entities) {
    if (e.type != "IFCRELCONTAINEDINSPATIALSTRUCTURE" || e.args.size() < 6) continue;
    const Ref* storey = std::get_if<Ref>(&e.args[5].v);
    const List* related = std::get_if<List>(&e.args[4].v);
    if (!storey || !related || !storey_names.count(storey->id)) continue;
    for (const Value& v : *related)
      if (const Entity* element = r.Get(v))
        if (auto it = facts.products.find(Resolver::Str(Resolver::Arg(*element, 0)));
            it != facts.products.end())
          it->second.storey = storey_names[storey->id];
  }
  // Storeys in file order (the map above iterates by hash).
  std::sort(facts.storeys.begin(), facts.storeys.end(),
            [](const auto& a, const auto& b) { return a.elevation_m < b.elevation_m; });
  return facts;
}

Result<IfcTextFacts> ReadIfcText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{"cannot open IFC file " + path.string()};
  std::stringstream text;
  text << in.rdbuf();
  return ParseIfcText(text.str(), path.string());
}

Eigen::Matrix3d IfcFromCad(const CadModel& model) {
  const Eigen::Vector3d up = model.up_axis.normalized();
  if (up.isApprox(Eigen::Vector3d::UnitZ())) return Eigen::Matrix3d::Identity();
  if (up.isApprox(Eigen::Vector3d::UnitY())) {
    Eigen::Matrix3d m;
    m << 1, 0, 0,  //
        0, 0, -1,  //
        0, 1, 0;
    return m;
  }
  return Eigen::Quaterniond::FromTwoVectors(up, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

}  // namespace plumbline
