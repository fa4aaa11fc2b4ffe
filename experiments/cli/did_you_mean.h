// "Did you mean --spp?": the candidate closest to a misspelt word, by edit distance
// (insertions, deletions, substitutions and swaps of neighbours each count one).
#pragma once

#include <string>
#include <vector>

namespace cli {

// Optimal string alignment distance between a and b.
int edit_distance(const std::string& a, const std::string& b);

// The candidate nearest to `word` when it is near enough to be a likely misspelling (at most
// one edit in four characters, at least one; or `word` is a prefix of exactly one candidate);
// empty otherwise.
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

} // namespace cli
