// SPDX-License-Identifier: MIT
// Errors the host library throws. Each message names what was wrong and with what value,
// so a vision program (or the CLI, which prints it on one line) can say why.
#pragma once

#include <stdexcept>
#include <string>

namespace headkit {

// Base of every headkit error.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An argument that is malformed: not finite, wrong size, not a rigid transform, ...
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

// A point at or behind a camera's lens plane: it has no pixel.
class BehindCamera : public Error {
 public:
  using Error::Error;
};

// A target the head cannot reach: inside the altitude-offset circle, behind the head,
// or outside the axes' range.
class Unreachable : public Error {
 public:
  using Error::Error;
};

}  // namespace headkit
