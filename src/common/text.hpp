// reactdem: small text helpers used at the input boundary ("did you mean" suggestions).
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace rd {

/// Levenshtein edit distance between a and b (number of single-character edits).
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate that `word` (3+ characters) begins, else the closest by edit distance, or ""
/// when none is within max(2, |word|/3).
std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);

/// " (did you mean 'x'?)" or "" when there is no close candidate.
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

/// Splits text at every `sep` ("a.b" -> {"a", "b"}; "" -> {""}).
std::vector<std::string> split(std::string_view text, char sep);

/// `text` without leading and trailing white space (space, tab, CR, LF, FF, VT).
std::string trim(std::string_view text);

/// Joins items with ", ".
std::string join(const std::vector<std::string>& items, std::string_view sep = ", ");

}  // namespace rd
