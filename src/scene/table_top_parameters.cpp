#include "mop/scene/table_top_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <type_traits>

#include "mop/core/error.hpp"

namespace mop::scene {
namespace {

using Type = TableTopParameter::Type;
using Setter = std::function<void(TableTopOptions&, const TableTopValue&)>;

struct Entry {
  TableTopParameter parameter;
  Setter set;  // empty for plain and cues (applied after the others)
};

std::string describe(const TableTopValue& v) {
  std::ostringstream s;
  std::visit([&s](const auto& x) { s << x; }, v);
  return s.str();
}

double asDouble(const std::string& name, const TableTopValue& v) {
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  throw InvalidArgument(name + ": expected a number, got " + describe(v));
}

std::int64_t asInt(const std::string& name, const TableTopValue& v) {
  if (const auto* i = std::get_if<std::int64_t>(&v)) return *i;
  if (const auto* d = std::get_if<double>(&v)) {
    if (std::isfinite(*d) && std::floor(*d) == *d) return static_cast<std::int64_t>(*d);
  }
  throw InvalidArgument(name + ": expected an integer, got " + describe(v));
}

bool asBool(const std::string& name, const TableTopValue& v) {
  if (const auto* b = std::get_if<bool>(&v)) return *b;
  throw InvalidArgument(name + ": expected true or false, got " + describe(v));
}

std::int64_t asNonNegative(const std::string& name, const TableTopValue& v) {
  const std::int64_t i = asInt(name, v);
  if (i < 0) throw InvalidArgument(name + ": must be >= 0, got " + std::to_string(i));
  return i;
}

// "--roi-min-height" → "roi_min_height".
std::string parameterName(const options::Field& f) {
  std::string n = f.name();
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
}

// The value of the `want`-th described field of the options visited.
struct FieldGetter {
  std::size_t want, i = 0;
  TableTopValue out;
  template <class M>
  void operator()(const M& m, const options::Field&) {
    if (i++ != want) return;
    if constexpr (std::is_same_v<M, bool>)
      out = m;
    else if constexpr (std::is_integral_v<M>)
      out = static_cast<std::int64_t>(m);
    else
      out = static_cast<double>(m);
  }
  template <class E>
  void operator()(const E& m, const options::Field&, const options::Names<E>& names) {
    if (i++ != want) return;
    for (const auto& [n, e] : names)
      if (e == m) out = n;
  }
};

// Sets the `want`-th described field of the options visited from `value`.
struct FieldSetter {
  std::size_t want;
  const TableTopValue& value;
  std::size_t i = 0;
  template <class M>
  void operator()(M& m, const options::Field& f) {
    if (i++ != want) return;
    const std::string name = parameterName(f);
    if constexpr (std::is_same_v<M, bool>)
      m = asBool(name, value);
    else if constexpr (std::is_integral_v<M> && std::is_unsigned_v<M>)
      m = static_cast<M>(asNonNegative(name, value));
    else if constexpr (std::is_integral_v<M>)
      m = static_cast<M>(asInt(name, value));
    else
      m = asDouble(name, value);
  }
  template <class E>
  void operator()(E& m, const options::Field& f, const options::Names<E>& names) {
    if (i++ != want) return;
    std::string known;
    for (const auto& [n, e] : names) {
      if (const auto* s = std::get_if<std::string>(&value); s && *s == n) {
        m = e;
        return;
      }
      known += (known.empty() ? "" : " or ") + n;
    }
    throw InvalidArgument(parameterName(f) + ": expected " + known + ", got " + describe(value));
  }
};

// One entry per described field of TableTopOptions, in order.
struct Lister {
  std::vector<Entry> entries;
  template <class M, class... Names>
  void operator()(const M&, const options::Field& f, const Names&...) {
    const std::size_t index = entries.size();
    Type type = Type::kDouble;
    if constexpr (sizeof...(Names) > 0)
      type = Type::kString;
    else if constexpr (std::is_same_v<M, bool>)
      type = Type::kBool;
    else if constexpr (std::is_integral_v<M>)
      type = Type::kInt;
    entries.push_back({{parameterName(f), type, f.help,
                        [index](const TableTopOptions& o) {
                          FieldGetter g{index, 0, {}};
                          options::forEachField(o, g);
                          return g.out;
                        }},
                       [index](TableTopOptions& o, const TableTopValue& v) {
                         FieldSetter s{index, v, 0};
                         options::forEachField(o, s);
                       }});
  }
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> table = [] {
    Lister l;
    const TableTopOptions defaults;
    options::forEachField(defaults, l);
    l.entries.push_back({{"plain", Type::kBool,
                          "the dissertation's pipeline alone (sec. 2.6.4): mean shift at 8 cm, "
                          "no cues, no colour edge, no footprint split",
                          [](const TableTopOptions&) { return TableTopValue(false); }},
                         {}});
    l.entries.push_back({{"cues", Type::kBool, "convex merge, support split and container merge",
                          [](const TableTopOptions& o) {
                            return TableTopValue(o.convex_merge.enabled &&
                                                 o.support_split.enabled &&
                                                 o.container_merge.enabled);
                          }},
                         {}});
    return l.entries;
  }();
  return table;
}

}  // namespace

const std::vector<TableTopParameter>& tableTopParameters() {
  static const std::vector<TableTopParameter> list = [] {
    std::vector<TableTopParameter> l;
    for (const auto& e : entries()) l.push_back(e.parameter);
    return l;
  }();
  return list;
}

std::string toString(TableTopParameter::Type t) {
  switch (t) {
    case Type::kBool:
      return "bool";
    case Type::kInt:
      return "int";
    case Type::kDouble:
      return "double";
    case Type::kString:
      return "string";
  }
  return "?";
}

TableTopOptions tableTopOptionsFrom(const std::map<std::string, TableTopValue>& given) {
  TableTopOptions o;
  bool plain = false, cues = false;
  for (const auto& [name, value] : given) {
    const Entry* entry = nullptr;
    for (const auto& e : entries())
      if (e.parameter.name == name) entry = &e;
    if (!entry) {
      std::string known;
      for (const auto& e : entries()) known += (known.empty() ? "" : ", ") + e.parameter.name;
      throw InvalidArgument("unknown scene option '" + name + "' (known: " + known + ")");
    }
    if (name == "plain") {
      plain = asBool(name, value);
    } else if (name == "cues") {
      cues = asBool(name, value);
    } else {
      entry->set(o, value);
    }
  }
  // As `mop scene --plain --cues`; the names given are the flags' with '_' for '-'.
  o = applyPlainAndCues(o, plain, cues, [&given](const std::string& flag) {
    std::string n = flag;
    std::replace(n.begin(), n.end(), '-', '_');
    return given.count(n) > 0;
  });
  o.validate();
  return o;
}

}  // namespace mop::scene
