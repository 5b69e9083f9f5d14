// SPDX-License-Identifier: Apache-2.0
// The planner registry, the one list of built-in planners, and the names of tasks. A new planner
// is a new file with its register_*() function and one line in register_builtin_planners.

#include "adom/planner.h"
#include "adom/selector_registry.h"

namespace adom {

void register_greedy(PlannerRegistry& registry);
void register_lookahead(PlannerRegistry& registry);
void register_retrieve(PlannerRegistry& registry);
void register_oracle(PlannerRegistry& registry);

void register_builtin_planners(PlannerRegistry& registry) {
  register_greedy(registry);
  register_lookahead(registry);
  register_retrieve(registry);
  register_oracle(registry);
}

PlannerRegistry& default_planner_registry() {
  static PlannerRegistry registry = [] {
    PlannerRegistry r;
    register_builtin_planners(r);
    return r;
  }();
  return registry;
}

const char* to_string(Task task) { return task == Task::kClear ? "clear" : "retrieve"; }

Result<Task> task_from_string(const std::string& name) {
  if (name == "clear") return Task::kClear;
  if (name == "retrieve") return Task::kRetrieve;
  return Error{"no task '" + name + "' (the tasks are clear and retrieve)"};
}

std::string PlannerChoice::label() const {
  return selector.name.empty() ? name : name + ":" + selector.name;
}

Result<PlannerChoice> planner_choice_from_string(const std::string& text) {
  PlannerChoice choice;
  const size_t colon = text.find(':');
  choice.name = text.substr(0, colon);
  if (colon != std::string::npos) choice.selector.name = text.substr(colon + 1);
  if (choice.name.empty() || (colon != std::string::npos && choice.selector.name.empty()))
    return Error{"a planner is NAME or NAME:SELECTOR (e.g. greedy:kba), not '" + text + "'"};
  return choice;
}

Result<std::unique_ptr<Planner>> PlannerRegistry::create(const PlannerChoice& choice,
                                                         const PlannerContext& context) const {
  const PlannerInfo* info = find(choice.name);
  if (!info) return Error{"no planner named '" + choice.name + "' (known: " + names() + ")"};
  auto values = complete_params(info->params, choice.params, "planner '" + choice.name + "'");
  if (!values) return Error{values.error()};
  if (auto e = context.physics.invalid_reason(); !e.empty()) return Error{e};
  SelectorChoice selector = choice.selector;
  if (!info->traits.uses_selector) {
    if (!selector.name.empty())
      return Error{"planner '" + choice.name + "' uses no selector, but was given '" +
                   selector.name + "'"};
  } else {
    if (selector.name.empty()) selector.name = info->default_selector;
    const SelectorInfo* s = default_registry().find(selector.name);
    if (!s)
      return Error{"planner '" + choice.name + "': no selector named '" + selector.name +
                   "' (known: " + default_registry().names() + ")"};
    // A planner asks its selector once per state it scores, inside a task that may already run
    // in parallel with others: one thread unless the user asked otherwise.
    for (const ParamSpec& p : s->params)
      if (p.name == "threads" && !selector.params.count("threads")) selector.params["threads"] = 1;
  }
  return info->make(*values, selector, context);
}

}  // namespace adom
