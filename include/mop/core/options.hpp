#pragma once
//! \file options.hpp
//! Options structs that describe their own fields: each field once, with the flag a user sets it
//! by, its help text and its allowed range or values, next to the struct's defaults. The CLI
//! binds its flags from these descriptions (apps/mop/bind_options.hpp), so the flag, the help
//! and the default shown are the library's; Python or ROS front ends can walk the same list.
//!
//! A struct opts in with a static member template listing its fields in order:
//!
//!     struct FuseOptions {
//!       int upsample = 3;
//!       bool radial = false;
//!       template <class Self, class Visitor>
//!       static void describeFields(Self& o, Visitor& v) {
//!         v(o.upsample, options::field("--upsample", "depth upsampling factor").range(1, 16));
//!         v(o.radial, options::field("--radial-depth", "depth holds distances along the rays"));
//!       }
//!     };
//!
//! `Self` is the struct or `const` struct, so one list serves readers and writers. A bool field is
//! a flag (given = true); every other field takes one value (a std::vector field: several).
//! Enumerations are described with their names: `v(o.matcher, field(...), {{"bm", kBlock}, ...})`.

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "mop/core/error.hpp"

namespace mop::options {

//! How a user sets one field.
struct Field {
  std::string flag;  //!< "--views" (or "-n,--views")
  std::string help;
  double min = -std::numeric_limits<double>::infinity();  //!< closed range when finite
  double max = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices;  //!< a string field's allowed values (empty = any)
  bool min_exclusive = false;        //!< the range is (min, max]: positive()
  bool is_required = false;          //!< a front end must ask for it (a string left empty)

  Field& range(double lo, double hi) {
    min = lo;
    max = hi;
    return *this;
  }
  Field& atLeast(double lo) {
    min = lo;
    return *this;
  }
  //! > 0.
  Field& positive() {
    min = 0;
    min_exclusive = true;
    return *this;
  }
  Field& required() {
    is_required = true;
    return *this;
  }
  Field& oneOf(std::vector<std::string> values) {
    choices = std::move(values);
    return *this;
  }
  bool hasRange() const { return std::isfinite(min) || std::isfinite(max); }
  //! The flag's long name without dashes and short aliases ("-n,--views" → "views").
  std::string name() const {
    std::string n = flag.substr(flag.rfind(',') == std::string::npos ? 0 : flag.rfind(',') + 1);
    while (!n.empty() && n.front() == '-') n.erase(n.begin());
    return n;
  }
  //! The flag as written on a command line ("-n,--views" → "--views").
  std::string longFlag() const { return "--" + name(); }
};

inline Field field(std::string flag, std::string help) {
  Field f;
  f.flag = std::move(flag);
  f.help = std::move(help);
  return f;
}

//! Names of an enumeration's values, in the order the help lists them.
template <class E>
using Names = std::vector<std::pair<std::string, E>>;

//! Calls `v(member, field)` (or `v(member, field, names)`) for every described field of `o`.
template <class T, class Visitor>
void forEachField(T& o, Visitor& v) {
  std::remove_const_t<T>::describeFields(o, v);
}

namespace detail {
struct Collector {
  std::vector<Field> fields;
  template <class M>
  void operator()(const M&, const Field& f) {
    fields.push_back(f);
  }
  template <class M, class E>
  void operator()(const M&, const Field& f, const Names<E>&) {
    fields.push_back(f);
  }
};

template <class M>
std::string text(const M& v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

struct RangeChecker {
  template <class M>
  void operator()(const M& value, const Field& f) {
    if constexpr (std::is_arithmetic_v<M> && !std::is_same_v<M, bool>) {
      const double d = static_cast<double>(value);
      if (f.hasRange() && !(d >= f.min && d <= f.max))
        throw InvalidArgument(f.longFlag() + " = " + text(value) + ": must be in [" + text(f.min) +
                              ", " + text(f.max) + "]");
    } else if constexpr (std::is_same_v<M, std::string>) {
      if (f.is_required && value.empty()) throw InvalidArgument(f.longFlag() + " is required");
      if (f.choices.empty()) return;
      for (const auto& c : f.choices)
        if (c == value) return;
      std::string known;
      for (const auto& c : f.choices) known += (known.empty() ? "" : ", ") + c;
      throw InvalidArgument(f.longFlag() + " = " + value + ": must be one of " + known);
    }
  }
  template <class M, class E>
  void operator()(const M&, const Field&, const Names<E>&) {}
};
}  // namespace detail

//! Items of a comma-separated value ("a,b,,c" → a, b, c).
inline std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

namespace detail {
struct ArgsWriter {
  std::vector<std::string> args;
  template <class M>
  void operator()(const M& value, const Field& f) {
    if constexpr (std::is_same_v<M, bool>) {
      if (value) args.push_back(f.longFlag());
    } else if constexpr (std::is_integral_v<M>) {
      args.insert(args.end(), {f.longFlag(), std::to_string(value)});
    } else if constexpr (std::is_floating_point_v<M>) {
      std::ostringstream s;
      s.precision(17);
      s << value;
      args.insert(args.end(), {f.longFlag(), s.str()});
    } else if constexpr (std::is_same_v<M, std::string>) {
      args.insert(args.end(), {f.longFlag(), value});
    }  // vectors: not passed on
  }
  template <class M, class E>
  void operator()(const M& value, const Field& f, const Names<E>& names) {
    for (const auto& [n, e] : names)
      if (e == value) args.insert(args.end(), {f.longFlag(), n});
  }
};
}  // namespace detail

//! `o` as command-line arguments ("--flag", "value", …; a bool field only when true), to pass
//! the options on to another run of the same flags.
template <class T>
std::vector<std::string> commandLine(const T& o) {
  detail::ArgsWriter w;
  forEachField(o, w);
  return w.args;
}

//! A comma-separated list of positive, increasing integers ("1,3,6"; empty = none given);
//! InvalidArgument naming `flag` otherwise.
inline std::vector<int> parseIncreasingInts(const std::string& text, const std::string& flag) {
  std::vector<int> out;
  if (text.empty()) return out;
  for (const std::string& item : splitList(text)) {
    std::size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || v < 1)
      throw InvalidArgument(flag + ": '" + item + "' is not a positive integer");
    if (!out.empty() && v <= out.back()) throw InvalidArgument(flag + ": values must increase");
    out.push_back(v);
  }
  if (out.empty()) throw InvalidArgument(flag + ": no values");
  return out;
}

//! The described fields of `T`, in order.
template <class T>
std::vector<Field> fieldsOf() {
  T o{};
  detail::Collector c;
  forEachField(o, c);
  return c.fields;
}

//! The described field of `T` whose flag is `name` ("views"); std::logic_error when none is.
template <class T>
Field fieldNamed(const std::string& name) {
  for (const Field& f : fieldsOf<T>())
    if (f.name() == name) return f;
  throw std::logic_error("no field --" + name + " is described");
}

//! Throws InvalidArgument "--flag = value: must be in [lo, hi]" (or "must be one of …") for the
//! first field of `o` outside its described range or choices.
template <class T>
void checkFields(const T& o) {
  detail::RangeChecker c;
  forEachField(o, c);
}

}  // namespace mop::options
