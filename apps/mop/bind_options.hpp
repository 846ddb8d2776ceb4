#pragma once
// CLI11 flags from an options struct's own field descriptions (mop/core/options.hpp): one flag per
// described field, bound to the field itself, with its help text, range or choices and the
// struct's default shown.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "mop/core/options.hpp"

namespace mop::cli {

namespace detail {
struct FieldAddresses {
  std::vector<const void*> p;
  template <class M, class... Rest>
  void operator()(const M& m, const options::Field&, const Rest&...) {
    p.push_back(&m);
  }
};
struct GivenCopier {
  const std::vector<CLI::Option*>& flags;
  const std::vector<const void*>& src;
  std::size_t i = 0;
  template <class M, class... Rest>
  void operator()(M& m, const options::Field&, const Rest&...) {
    if (flags[i] && flags[i]->count() > 0) m = *static_cast<const M*>(src[i]);
    ++i;
  }
};
}  // namespace detail

//! The flags bound to an options struct's fields, one per described field in order (nullptr for a
//! field left out).
template <class T>
struct BoundOptions {
  std::vector<CLI::Option*> flags;

  //! Whether the flag named `name` ("views" or "--views") was given on the command line.
  bool given(const std::string& name) const {
    for (CLI::Option* o : flags)
      if (o && (o->check_name(name) || o->check_name("--" + name))) return o->count() > 0;
    return false;
  }

  //! Copies every field whose flag was given from `from` (the struct the flags were bound to) onto
  //! `to`: options given on the command line over another base (`--extended`, `--quick`).
  void copyGiven(const T& from, T& to) const;
};

namespace detail {

template <class M>
CLI::Validator rangeOf(const options::Field& f) {
  const M lo = std::isfinite(f.min) ? static_cast<M>(f.min) : std::numeric_limits<M>::lowest();
  const M hi = std::isfinite(f.max) ? static_cast<M>(f.max) : std::numeric_limits<M>::max();
  if (std::isfinite(f.max)) return CLI::Range(lo, hi);
  if (f.min == 0) return f.min_exclusive ? CLI::PositiveNumber : CLI::NonNegativeNumber;
  // A lower bound only: "[lo, ∞)", shown as such.
  return CLI::Validator(
      [lo](std::string& s) {
        M v{};
        if (!CLI::detail::lexical_cast(s, v) || v < lo)
          return "value " + s + " is not >= " + CLI::detail::to_string(lo);
        return std::string();
      },
      ">= " + CLI::detail::to_string(lo));
}

template <class T>
struct Binder {
  CLI::App* cmd;
  const std::vector<std::string>& skip;
  BoundOptions<T> bound;

  bool skipped(const options::Field& f) const {
    return std::find(skip.begin(), skip.end(), f.name()) != skip.end();
  }

  template <class M>
  void operator()(M& m, const options::Field& f) {
    if (skipped(f)) {
      bound.flags.push_back(nullptr);
      return;
    }
    CLI::Option* o = nullptr;
    if constexpr (std::is_same_v<M, bool>) {
      o = cmd->add_flag(f.flag, m, f.help);
    } else {
      o = cmd->add_option(f.flag, m, f.help)->capture_default_str();
      if constexpr (std::is_arithmetic_v<M>)
        if (f.hasRange()) o->check(rangeOf<M>(f));
      if (!f.choices.empty()) o->check(CLI::IsMember(f.choices));
    }
    if (f.is_required) o->required();
    bound.flags.push_back(o);
  }

  template <class E>
  void operator()(E& m, const options::Field& f, const options::Names<E>& names) {
    if (skipped(f)) {
      bound.flags.push_back(nullptr);
      return;
    }
    // Taken by name (as a string option with its choices), the default shown by name.
    std::vector<std::string> keys;
    std::string shown;
    for (const auto& [n, e] : names) {
      keys.push_back(n);
      if (e == m) shown = n;
    }
    E* target = &m;
    CLI::Option* o = cmd->add_option_function<std::string>(
                            f.flag,
                            [target, names](const std::string& s) {
                              for (const auto& [n, e] : names)
                                if (n == s) *target = e;
                            },
                            f.help)
                         ->check(CLI::IsMember(keys))
                         ->default_str(shown);
    bound.flags.push_back(o);
  }
};

}  // namespace detail

template <class T>
void BoundOptions<T>::copyGiven(const T& from, T& to) const {
  detail::FieldAddresses src;
  options::forEachField(from, src);
  detail::GivenCopier copy{flags, src.p};
  options::forEachField(to, copy);
}

//! Adds one flag to `cmd` per described field of `opts` (bound to the field; `opts` must outlive
//! the parse), except the fields named in `skip` ("views", without dashes).
template <class T>
BoundOptions<T> bindOptions(CLI::App* cmd, T& opts, const std::vector<std::string>& skip = {}) {
  detail::Binder<T> b{cmd, skip, {}};
  options::forEachField(opts, b);
  return b.bound;
}

}  // namespace mop::cli
