// Exceptions thrown by the core. The bindings map InvalidArgument to Python's
// ValueError, Cancelled to mocaplabel.Cancelled and every other MocapError to
// mocaplabel.MocapError, so no error is ever printed and swallowed.
#pragma once

#include <stdexcept>
#include <string>

namespace mocaplabel {

// Base of every domain error the library raises.
class MocapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A caller passed an argument of the wrong shape or value.
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A file could not be read or written; the message names the file.
class FileFormatError : public MocapError {
 public:
  using MocapError::MocapError;
};

// The progress callback asked to stop.
class Cancelled : public MocapError {
 public:
  Cancelled() : MocapError("cancelled") {}
};

}  // namespace mocaplabel
