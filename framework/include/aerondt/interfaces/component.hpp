// Base of every plugin component. Lifecycle, the same for all kinds:
//   construct (factory, with validated ParamSet; may throw ConfigError)
//   -> activate(context)   once, before first use; may throw
//   -> hot methods         as documented per interface, never throw
//   -> deactivate()        once; must leave hardware safe
//   -> destroy
#pragma once

#include "aerondt/core/params.hpp"

namespace aerondt {

class Clock;
class EventLog;

struct ComponentContext {
  const Clock* clock = nullptr;    ///< injected time source
  EventLog* events = nullptr;      ///< may be null
  unsigned seed = 1;               ///< for any randomness
};

class Component {
 public:
  virtual ~Component() = default;
  Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  virtual void activate(const ComponentContext& /*ctx*/) {}
  virtual void deactivate() {}
};

}  // namespace aerondt
