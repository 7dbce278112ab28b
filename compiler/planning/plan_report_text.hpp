#pragma once
// A plan's figures as text for people (scara-cc --report): one figure per line, then one line
// per pen-up move and per ring.
#include <string>

#include "compiler/planning/plan.hpp"

namespace scara::compiler {

//! `options`: those the plan was made with (its period and phi-tol are shown).
std::string plan_report_text(const PlanResult& result, const PlanOptions& options);

}  // namespace scara::compiler
