// The run configuration's system section as the programming-session pipeline takes it.
#pragma once

#include "operator/session_settings.hpp"
#include "study/configuration.hpp"

namespace ersa::cli {

inline op::SessionSettings session_settings(const study::SystemConfig& s) {
  op::SessionSettings out;
  out.session.recognizer = s.recognizer;
  out.session.programmer = s.programmer;
  // Checked when the configuration was read (study/configuration.cpp): value() cannot throw there.
  out.session.interface = ersa::Interface::make(s.interface).value();
  out.motion = s.motion;
  out.perception = s.perception;
  return out;
}

}  // namespace ersa::cli
