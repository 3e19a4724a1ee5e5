// Schema: YAML documents checked against JSON Schemas with valijson.
//
// The YAML tree is converted to JSON with each scalar typed by what the schema expects at its
// place (yaml-cpp's own conversions, so a value reads the same in validation and in the
// reader), validated with strict types, and every failure valijson reports is mapped back to
// its YAML node. Messages are made here from the failing subschema (valijson's own wording
// is the fallback), so that they say what to write instead.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <tuple>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include "seal/common/config.hpp"

namespace seal::common {

using nlohmann::json;

namespace {

constexpr int kMaxDepth = 32;

// Follows local $ref pointers ("#/definitions/x").
const json& resolve(const json& root, const json& frag) {
  const json* f = &frag;
  for (int i = 0; i < kMaxDepth && f->is_object() && f->contains("$ref"); ++i) {
    const std::string ref = (*f)["$ref"].get<std::string>();
    if (ref.rfind("#", 0) != 0) break;
    f = &root.at(json::json_pointer(ref.substr(1)));
  }
  return *f;
}

std::vector<const json*> branches(const json& root, const json& frag) {
  std::vector<const json*> out;
  for (const char* k : {"oneOf", "anyOf", "allOf"}) {
    if (frag.is_object() && frag.contains(k) && frag[k].is_array()) {
      for (const auto& b : frag[k]) out.push_back(&resolve(root, b));
    }
  }
  return out;
}

// The subschema of member `key` (nullptr when the schema says nothing about it).
const json* member_schema(const json& root, const json& frag, const std::string& key,
                          int depth = 0) {
  if (!frag.is_object() || depth > kMaxDepth) return nullptr;
  if (frag.contains("properties") && frag["properties"].contains(key))
    return &resolve(root, frag["properties"][key]);
  for (const json* b : branches(root, frag)) {
    if (const json* m = member_schema(root, *b, key, depth + 1)) return m;
  }
  if (frag.contains("additionalProperties") && frag["additionalProperties"].is_object()) {
    return &resolve(root, frag["additionalProperties"]);
  }
  return nullptr;
}

const json* item_schema(const json& root, const json& frag, std::size_t index, int depth = 0) {
  if (!frag.is_object() || depth > kMaxDepth) return nullptr;
  if (frag.contains("items")) {
    const json& items = frag["items"];
    if (items.is_object()) return &resolve(root, items);
    if (items.is_array() && index < items.size()) return &resolve(root, items[index]);
  }
  for (const json* b : branches(root, frag)) {
    if (const json* m = item_schema(root, *b, index, depth + 1)) return m;
  }
  return nullptr;
}

// The JSON types a schema admits at a place ("number" admits integers too).
void admitted_types(const json& root, const json& frag, std::set<std::string>& out, int depth = 0) {
  if (!frag.is_object() || depth > kMaxDepth) return;
  if (frag.contains("type")) {
    const json& t = frag["type"];
    if (t.is_string()) out.insert(t.get<std::string>());
    if (t.is_array()) {
      for (const auto& x : t) out.insert(x.get<std::string>());
    }
  }
  auto add_value = [&](const json& v) {
    if (v.is_boolean())
      out.insert("boolean");
    else if (v.is_number_integer())
      out.insert("integer");
    else if (v.is_number())
      out.insert("number");
    else if (v.is_string())
      out.insert("string");
  };
  if (frag.contains("enum")) {
    for (const auto& v : frag["enum"]) add_value(v);
  }
  if (frag.contains("const")) add_value(frag["const"]);
  for (const json* b : branches(root, frag)) admitted_types(root, *b, out, depth + 1);
}

// A YAML scalar as the JSON value of the first admitted type it converts to.
json scalar_to_json(const YAML::Node& n, const std::set<std::string>& types) {
  const std::string& text = n.Scalar();
  if (n.Tag() == "!") return text;  // quoted: always a string
  const bool any = types.empty();
  bool b = false;
  if ((any || types.count("boolean")) && YAML::convert<bool>::decode(n, b)) {
    if (!any || text == "true" || text == "false") return b;
  }
  long long i = 0;
  double d = 0;
  // yaml-cpp reads 0x / 0o integers but not as double: a field that only admits "number" (read
  // with as<double>) takes such text as a string, so the schema refuses what the reader cannot.
  if ((any || types.count("integer") || types.count("number")) &&
      YAML::convert<long long>::decode(n, i) &&
      (any || types.count("integer") || YAML::convert<double>::decode(n, d)))
    return i;
  if ((any || types.count("number")) && YAML::convert<double>::decode(n, d)) return d;
  return text;
}

json to_json(const json& root, const YAML::Node& n, const json* frag) {
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      json out = json::object();
      for (const auto& kv : n) {
        const std::string key = kv.first.Scalar();
        out[key] = to_json(root, kv.second, frag ? member_schema(root, *frag, key) : nullptr);
      }
      return out;
    }
    case YAML::NodeType::Sequence: {
      json out = json::array();
      for (std::size_t i = 0; i < n.size(); ++i)
        out.push_back(to_json(root, n[i], frag ? item_schema(root, *frag, i) : nullptr));
      return out;
    }
    case YAML::NodeType::Scalar: {
      std::set<std::string> types;
      if (frag) admitted_types(root, *frag, types);
      return scalar_to_json(n, types);
    }
    default: return nullptr;
  }
}

// One place in the document: its YAML node, JSON value, subschema and dotted field.
struct Place {
  YAML::Node node;
  const json* value = nullptr;
  const json* schema = nullptr;
  std::string field;
};

std::optional<Place> place_of(const json& root, const YAML::Node& doc, const json& value,
                              const std::vector<std::string>& context) {
  Place p{doc, &value, &root, ""};
  for (std::size_t i = 1; i < context.size(); ++i) {  // context[0] is "<root>"
    const std::string& c = context[i];
    if (c.size() < 2 || c.front() != '[' || c.back() != ']') return std::nullopt;
    const std::string key = c.substr(1, c.size() - 2);
    if (p.node.IsSequence()) {
      std::size_t idx = 0;
      try {
        idx = std::stoul(key);
      } catch (const std::exception&) {
        return std::nullopt;
      }
      if (idx >= p.node.size() || !p.value->is_array()) return std::nullopt;
      p.node.reset(p.node[idx]);  // reset rebinds; operator= would overwrite the document
      p.value = &(*p.value)[idx];
      p.schema = p.schema ? item_schema(root, *p.schema, idx) : nullptr;
      p.field += "[" + key + "]";
    } else if (p.node.IsMap()) {
      if (!p.value->is_object() || !p.value->contains(key)) return std::nullopt;
      p.node.reset(p.node[key]);
      p.value = &(*p.value)[key];
      p.schema = p.schema ? member_schema(root, *p.schema, key) : nullptr;
      p.field = join_field(p.field, key);
    } else {
      return std::nullopt;
    }
  }
  if (p.schema) p.schema = &resolve(root, *p.schema);
  return p;
}

std::string number_text(const json& v) { return v.dump(); }

// The bounds a numeric subschema sets (null when it sets none on that side).
struct Bounds {
  const json* lo = nullptr;
  const json* hi = nullptr;
  bool lo_open = false, hi_open = false;
};

Bounds bounds_of(const json& s) {
  Bounds b;
  b.lo_open = s.contains("exclusiveMinimum");
  b.hi_open = s.contains("exclusiveMaximum");
  if (b.lo_open)
    b.lo = &s["exclusiveMinimum"];
  else if (s.contains("minimum"))
    b.lo = &s["minimum"];
  if (b.hi_open)
    b.hi = &s["exclusiveMaximum"];
  else if (s.contains("maximum"))
    b.hi = &s["maximum"];
  return b;
}

// A value as quoted in a message: long ones are cut, so that a wrong file does not flood it.
std::string shorten(const std::string& text) {
  constexpr std::size_t kMax = 60;
  std::string one_line = text;
  for (char& c : one_line) {
    if (c == '\n') c = ' ';
  }
  return one_line.size() <= kMax ? one_line : one_line.substr(0, kMax) + "...";
}

std::string value_text(const YAML::Node& n, const json& v) {
  return shorten(n.IsScalar() ? n.Scalar() : v.dump());
}

std::string type_phrase(const std::set<std::string>& types) {
  static const std::map<std::string, std::string> names = {
      {"string", "a string"},       {"number", "a number"},  {"integer", "an integer"},
      {"boolean", "true or false"}, {"object", "a mapping"}, {"array", "a list"},
      {"null", "nothing"}};
  std::string out;
  for (const auto& t : types) {
    if (t == "integer" && types.count("number")) continue;
    const auto it = names.find(t);
    out += (out.empty() ? "" : " or ") + (it == names.end() ? t : it->second);
  }
  return out;
}

std::string got_phrase(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: return "got a mapping";
    case YAML::NodeType::Sequence: return "got a list";
    case YAML::NodeType::Scalar: return "got '" + shorten(n.Scalar()) + "'";
    default: return "got nothing";
  }
}

bool type_ok(const json& v, const std::set<std::string>& types) {
  if (types.empty()) return true;
  if (v.is_null()) return types.count("null") > 0;
  if (v.is_boolean()) return types.count("boolean") > 0;
  if (v.is_number_integer()) return types.count("integer") || types.count("number");
  if (v.is_number()) return types.count("number") > 0;
  if (v.is_string()) return types.count("string") > 0;
  if (v.is_object()) return types.count("object") > 0;
  if (v.is_array()) return types.count("array") > 0;
  return false;
}

std::string list_text(const json& values) {
  std::string out;
  for (const auto& v : values)
    out += (out.empty() ? "" : ", ") + (v.is_string() ? v.get<std::string>() : v.dump());
  return out;
}

using Found = std::vector<LocatedError>;

struct Describer {
  const json& root;
  const std::string& file;
  const std::set<std::string>& from_set;

  void add(Found& out, const YAML::Node& node, const std::string& field,
           const std::string& message) const {
    try {
      fail_at(node, file, field, message, from_set);
    } catch (const LocatedError& e) {
      out.push_back(e);
    }
  }

  bool check_number(Found& out, const Place& p, const json& s) const {
    const json& v = *p.value;
    if (!v.is_number()) return false;
    const double x = v.get<double>();
    const Bounds b = bounds_of(s);
    if (!b.lo && !b.hi) return false;
    const bool below =
        b.lo && (b.lo_open ? !(x > b.lo->get<double>()) : !(x >= b.lo->get<double>()));
    const bool above =
        b.hi && (b.hi_open ? !(x < b.hi->get<double>()) : !(x <= b.hi->get<double>()));
    if (!below && !above && std::isfinite(x)) return false;
    add(out, p.node, p.field,
        "value " + value_text(p.node, v) + " out of range " + schema_interval(s));
    return true;
  }

  bool check_object(Found& out, const Place& p, const json& s) const {
    if (!p.node.IsMap()) return false;
    bool found = false;
    if (s.contains("additionalProperties") && s["additionalProperties"] == false &&
        s.contains("properties")) {
      std::vector<std::string> known;
      for (const auto& kv : s["properties"].items()) known.push_back(kv.key());
      std::sort(known.begin(), known.end());
      for (const auto& kv : p.node) {
        const std::string key = kv.first.Scalar();
        if (std::find(known.begin(), known.end(), key) != known.end()) continue;
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        add(out, kv.first, join_field(p.field, key),
            "unknown field (expected one of: " + list + ")");
        found = true;
      }
    }
    if (s.contains("required")) {
      for (const auto& r : s["required"]) {
        const std::string key = r.get<std::string>();
        if (p.value->contains(key)) continue;
        add(out, p.node, join_field(p.field, key), "missing required field");
        found = true;
      }
    }
    return found;
  }

  bool check_array(Found& out, const Place& p, const json& s) const {
    if (!p.value->is_array()) return false;
    const std::size_t n = p.value->size();
    if (s.contains("minItems") && n < s["minItems"].get<std::size_t>()) {
      add(out, p.node, p.field,
          "expected at least " + s["minItems"].dump() + " items, got " + std::to_string(n));
      return true;
    }
    if (s.contains("maxItems") && n > s["maxItems"].get<std::size_t>()) {
      add(out, p.node, p.field,
          "expected at most " + s["maxItems"].dump() + " items, got " + std::to_string(n));
      return true;
    }
    return false;
  }

  bool check_string(Found& out, const Place& p, const json& s) const {
    if (!p.value->is_string()) return false;
    const std::string& v = p.value->get_ref<const std::string&>();
    if (s.contains("minLength") && v.size() < s["minLength"].get<std::size_t>()) {
      add(out, p.node, p.field,
          v.empty() ? "must not be empty"
                    : "shorter than " + s["minLength"].dump() + " characters");
      return true;
    }
    if (s.contains("pattern")) {
      try {
        if (!std::regex_search(v, std::regex(s["pattern"].get<std::string>()))) {
          const std::string hint = s.contains("x-pattern-hint")
                                       ? s["x-pattern-hint"].get<std::string>()
                                       : "the pattern " + s["pattern"].get<std::string>();
          add(out, p.node, p.field, "value '" + v + "' does not match " + hint);
          return true;
        }
      } catch (const std::regex_error&) {
      }
    }
    return false;
  }

  // Checks the simple keywords of the subschema at `p`; true when it found the problem.
  bool describe(Found& out, const Place& p, int depth = 0) const {
    if (!p.schema || depth > kMaxDepth) return false;
    const json& s = *p.schema;
    std::set<std::string> types;
    if (s.contains("type")) admitted_types(root, json{{"type", s["type"]}}, types);
    if (!type_ok(*p.value, types)) {
      add(out, p.node, p.field, "expected " + type_phrase(types) + ", " + got_phrase(p.node));
      return true;
    }
    if (s.contains("enum") &&
        std::find(s["enum"].begin(), s["enum"].end(), *p.value) == s["enum"].end()) {
      add(out, p.node, p.field,
          "unknown value '" + value_text(p.node, *p.value) +
              "' (expected one of: " + list_text(s["enum"]) + ")");
      return true;
    }
    if (s.contains("const") && s["const"] != *p.value) {
      add(out, p.node, p.field,
          "expected " + list_text(json::array({s["const"]})) + ", got '" +
              value_text(p.node, *p.value) + "'");
      return true;
    }
    if (check_number(out, p, s) || check_string(out, p, s) || check_array(out, p, s)) return true;
    if (check_object(out, p, s)) return true;
    return describe_alternatives(out, p, depth);
  }

  // oneOf / anyOf: the one branch whose type fits says what is wrong; else list the forms.
  bool describe_alternatives(Found& out, const Place& p, int depth) const {
    const json& s = *p.schema;
    std::vector<const json*> alts;
    for (const char* k : {"oneOf", "anyOf"}) {
      if (s.contains(k)) {
        for (const auto& b : s[k]) alts.push_back(&resolve(root, b));
      }
    }
    if (alts.empty()) return false;
    std::vector<const json*> fitting;
    for (const json* b : alts) {
      std::set<std::string> t;
      admitted_types(root, *b, t);
      if (type_ok(*p.value, t)) fitting.push_back(b);
    }
    if (fitting.size() == 1) {
      Place q = p;
      q.schema = fitting.front();
      if (describe(out, q, depth + 1)) return true;
    }
    std::string forms;
    for (const json* b : alts) {
      std::string f;
      if (b->contains("description"))
        f = (*b)["description"].get<std::string>();
      else {
        std::set<std::string> t;
        admitted_types(root, *b, t);
        f = type_phrase(t);
      }
      forms += (forms.empty() ? "" : "; ") + f;
    }
    add(out, p.node, p.field, "expected one of: " + forms + "; " + got_phrase(p.node));
    return true;
  }
};

bool is_prefix(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  return a.size() < b.size() && std::equal(a.begin(), a.end(), b.begin());
}

}  // namespace

std::string schema_interval(const nlohmann::json& s) {
  const Bounds b = bounds_of(s);
  if (!b.lo && !b.hi) return "";
  return std::string(b.lo && !b.lo_open ? "[" : "(") + (b.lo ? number_text(*b.lo) : "-inf") + ", " +
         (b.hi ? number_text(*b.hi) : "inf") + (b.hi && !b.hi_open ? "]" : ")");
}

struct Schema::Impl {
  nlohmann::json doc;
  valijson::Schema schema;
};

Schema::Schema(std::string_view json_text) : impl_(std::make_unique<Impl>()) {
  try {
    impl_->doc = json::parse(json_text);
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    valijson::adapters::NlohmannJsonAdapter adapter(impl_->doc);
    parser.populateSchema(adapter, impl_->schema);
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("bad JSON Schema: ") + e.what());
  }
}

Schema::~Schema() = default;
Schema::Schema(Schema&&) noexcept = default;
Schema& Schema::operator=(Schema&&) noexcept = default;

const nlohmann::json& Schema::json() const { return impl_->doc; }

std::vector<LocatedError> Schema::violations(const YAML::Node& doc, const std::string& file,
                                             const std::set<std::string>& from_set) const {
  // valijson's string lengths read past their table on malformed UTF-8: reject it first.
  try {
    check_utf8(doc, file, from_set);
  } catch (const LocatedError& e) {
    return {e};
  }
  const nlohmann::json& root = impl_->doc;
  const nlohmann::json value = to_json(root, doc, &root);
  valijson::Validator validator(valijson::Validator::kStrongTypes);
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter target(value);
  if (validator.validate(impl_->schema, target, &results)) return {};

  std::vector<valijson::ValidationResults::Error> errors(results.begin(), results.end());
  std::vector<std::vector<std::string>> leaves;
  std::map<std::vector<std::string>, std::string> first_description;
  for (const auto& e : errors) {
    first_description.emplace(e.context, e.description);
    const bool leaf = std::none_of(errors.begin(), errors.end(),
                                   [&](const auto& o) { return is_prefix(e.context, o.context); });
    if (leaf && std::find(leaves.begin(), leaves.end(), e.context) == leaves.end())
      leaves.push_back(e.context);
  }
  const Describer d{root, file, from_set};
  Found found;
  for (const auto& ctx : leaves) {
    const auto p = place_of(root, doc, value, ctx);
    if (p && d.describe(found, *p)) continue;
    std::string field;
    for (std::size_t i = 1; i < ctx.size(); ++i)
      field = join_field(field, ctx[i].substr(1, ctx[i].size() - 2));
    d.add(found, p ? p->node : doc, p ? p->field : field, first_description[ctx]);
  }
  // Document order (values from --set, which have no line, first); one error per place.
  std::stable_sort(found.begin(), found.end(), [](const LocatedError& a, const LocatedError& b) {
    return std::make_pair(a.line(), a.column()) < std::make_pair(b.line(), b.column());
  });
  std::vector<LocatedError> out;
  for (auto& e : found) {
    const bool dup = std::any_of(out.begin(), out.end(), [&](const LocatedError& o) {
      return o.line() == e.line() && o.column() == e.column() && o.field() == e.field() &&
             o.message() == e.message();
    });
    if (!dup) out.push_back(e);
  }
  return out;
}

void Schema::validate(const YAML::Node& doc, const std::string& file,
                      const std::set<std::string>& from_set) const {
  auto v = violations(doc, file, from_set);
  if (!v.empty()) throw v.front();
}

}  // namespace seal::common
