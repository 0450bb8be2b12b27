#pragma once
// The figures by which gradings are compared on recordings (SPEC §13 "Grading"): how well the
// session costs separate labelled performances (the area under the ROC curve), and how well they
// order people as clinicians do (Spearman's rank correlation).

#include <span>

namespace tandem::eval {

// P(a mistaken performance costs more than a correct one), ties counted half: the
// Mann-Whitney U statistic over both counts. NaN when either is empty.
float areaUnderCurve(std::span<const float> correct, std::span<const float> mistaken);

// Spearman's rho: Pearson's correlation of the ranks, tied values given the mean of the ranks
// they span. NaN with fewer than two pairs, sizes that differ, or a sample without spread.
float spearman(std::span<const float> x, std::span<const float> y);

}  // namespace tandem::eval
