#pragma once
/// @file
/// Parses a user's JSON file with errors a user can act on: the line of a
/// syntax error, and the key of a number past a double's range ("x_cm:
/// 1e309"), which the JSON library reports with neither.
///
///     const nlohmann::json j = core::ParseJsonText(text, "my_layout.json");  // throws std::invalid_argument

#include <cstddef>
#include <stdexcept>
#include <string>

#include "core/json.h"

namespace mearm::core {

/// The 1-based line of byte `offset` in `text`.
inline std::size_t LineOfByte(const std::string& text, std::size_t offset) {
  std::size_t line = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

/// Parses `text`; throws std::invalid_argument "SOURCE:LINE: ..." naming
/// what is wrong and, for an out-of-range number, its key.
/// `JsonT`: nlohmann::json or nlohmann::ordered_json.
template <typename JsonT = nlohmann::json>
JsonT ParseJsonText(const std::string& text, const std::string& source) {
  std::string last_key;
  const typename JsonT::parser_callback_t remember_keys = [&](int, typename JsonT::parse_event_t event, JsonT& parsed) {
    if (event == JsonT::parse_event_t::key) last_key = parsed.template get<std::string>();
    return true;
  };
  try {
    return JsonT::parse(text, remember_keys);
  } catch (const nlohmann::json::parse_error& e) {
    std::string why = e.what();
    why = why.substr(why.find("] ") + 2);  // drop the library's "[json.exception.parse_error.101] "
    throw std::invalid_argument(source + ":" + std::to_string(LineOfByte(text, e.byte == 0 ? 0 : e.byte - 1)) +
                                ": not valid JSON (" + why + "): fix the file");
  } catch (const nlohmann::json::exception& e) {  // 406: a number past a double's range
    const std::string why = e.what();
    const std::size_t q = why.find('\'');
    const std::string number = q == std::string::npos ? "" : why.substr(q + 1, why.rfind('\'') - q - 1);
    const std::size_t at = number.empty() ? std::string::npos : text.find(number);
    const std::string line = at == std::string::npos ? "" : ":" + std::to_string(LineOfByte(text, at));
    throw std::invalid_argument(source + line + ": " + (last_key.empty() ? "a value" : last_key) + ": " + number +
                                " is past a double's range (|x| < 1.8e308): give a finite number");
  }
}

}  // namespace mearm::core
