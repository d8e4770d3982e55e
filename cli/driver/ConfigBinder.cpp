#include "cli/driver/ConfigBinder.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <variant>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/Error.hpp"
#include "core/ParameterSet.hpp"

namespace granlc::cli {

namespace {

const char* tomlTypeName(toml::node_type t) {
  switch (t) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "an unknown value";
  }
}

std::string numberText(const toml::node& n) {
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* f = n.as_floating_point()) return fmt::format("{}", f->get());
  return {};
}

bool isNumber(const toml::node& n) { return n.is_integer() || n.is_floating_point(); }

// The text form of `node` for Parameter::setFromString, after checking the TOML type
// against the parameter's type.
std::string valueText(const Parameter& p, const toml::node& node) {
  const auto wrongType = [&](const char* expected) {
    return InputError(p.key + ": expected " + expected + ", got " + tomlTypeName(node.type()));
  };
  return std::visit(
      [&](auto* target) -> std::string {
        using T = std::remove_pointer_t<decltype(target)>;
        if constexpr (std::is_same_v<T, bool>) {
          if (const auto* b = node.as_boolean()) return b->get() ? "true" : "false";
          throw wrongType("a boolean (true or false)");
        } else if constexpr (std::is_same_v<T, int>) {
          if (node.is_integer()) return numberText(node);
          // 8.0 reads as 8; 8.5 is left to setFromString to reject ("must be an integer").
          if (node.is_floating_point()) return numberText(node);
          throw wrongType("an integer");
        } else if constexpr (std::is_same_v<T, double>) {
          if (isNumber(node)) return numberText(node);
          throw wrongType("a number");
        } else if constexpr (std::is_same_v<T, std::string>) {
          if (const auto* s = node.as_string()) return s->get();
          throw wrongType("a string");
        } else {
          if (isNumber(node)) return numberText(node);
          const auto* arr = node.as_array();
          if (arr == nullptr) throw wrongType("an array of numbers");
          std::string text;
          for (std::size_t i = 0; i < arr->size(); ++i) {
            const toml::node& el = *arr->get(i);
            if (!isNumber(el))
              throw InputError(p.key + ": expected an array of numbers, element " +
                               std::to_string(i + 1) + " is " + tomlTypeName(el.type()));
            if (i) text += ",";
            text += numberText(el);
          }
          return text;
        }
      },
      p.target);
}

}  // namespace

void ConfigBinder::applyFile(const std::string& file) const {
  // Only a regular file: a directory would read as an empty file, and a FIFO without a
  // writer would block forever.
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw InputError("cannot read config file '" + file + "': " +
                     (std::filesystem::is_directory(status) ? "it is a directory" : "it is not a regular file"));
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    const int e = errno;
    throw InputError("cannot read config file '" + file + "': " +
                     (e != 0 ? std::strerror(e) : "cannot open"));
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError("cannot read config file '" + file + "'");
  applyText(ss.str(), file);
}

void ConfigBinder::applyText(const std::string& text, const std::string& source) const {
  toml::table table;
  try {
    table = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw InputError(fmt::format("{}:{}:{}: malformed TOML: {}", source, where.line, where.column,
                                 e.description()));
  }
  for (auto&& [key, node] : table) {
    const std::string k(key.str());
    const std::string where = fmt::format("{}:{}: ", source, key.source().begin.line);
    if (node.is_table()) {
      throw InputError(where + "'" + k +
                       "' is a table; granlc config files are flat `key = value` lines "
                       "without [tables] or dotted keys");
    }
    if (node.is_array_of_tables())
      throw InputError(where + "'" + k + "' is an array of tables; config files are flat");
    try {
      const Parameter* p = params_.find(k);
      if (p == nullptr) {
        params_.set(k, "");  // throws the "unknown parameter ... (did you mean ...)" error
        throw InputError("unknown parameter '" + k + "'");
      }
      p->setFromString(valueText(*p, node));
    } catch (const InputError& e) {
      throw InputError(where + e.what());
    }
  }
}

}  // namespace granlc::cli
