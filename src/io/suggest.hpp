#pragma once
// "Did you mean" suggestions from the edit distance between a word and the known words.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flexdyn::io::detail {

/// Optimal-string-alignment distance (insertions, deletions, substitutions and transpositions
/// of neighbours count 1), ignoring case.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate nearest to `word` if it is near enough to be a likely typo: distance at most
/// max(1, length / 3) and below the word's length. Ties go to the candidate whose differing
/// characters are nearest in the character set ('EI4' -> 'EI3' rather than 'EI2').
std::optional<std::string> closest(std::string_view word,
                                   const std::vector<std::string>& candidates);

/// " (did you mean 'x'?)" or "".
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

/// "a, b, c" (or "a, b or c" with last = "or").
std::string join(const std::vector<std::string>& words, std::string_view last = ",");

}  // namespace flexdyn::io::detail
