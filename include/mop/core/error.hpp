#pragma once
//! \file error.hpp
//! The exception hierarchy of mop. Library code throws these at API and file boundaries;
//! it never calls exit(). The CLI maps them to exit codes (1 bad data, 2 bad usage).

#include <stdexcept>
#include <string>

namespace mop {

//! Base of every error mop throws.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

//! A file could not be read or written, or its contents are not what its format requires.
//! The message always names the file.
class IoError : public Error {
 public:
  IoError(const std::string& path, const std::string& problem)
      : Error(path + ": " + problem), path_(path), problem_(problem) {}
  const std::string& path() const noexcept { return path_; }
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::string path_;
  std::string problem_;
};

//! Input data (images, clouds, features) is unusable for the requested operation.
class DataError : public Error {
 public:
  explicit DataError(const std::string& what) : Error(what) {}
};

//! An options struct or argument holds an invalid value; the message names the field and value.
class InvalidArgument : public Error {
 public:
  explicit InvalidArgument(const std::string& what) : Error(what) {}
};

//! A required system facility (e.g. an EGL device) is not available.
class UnavailableError : public Error {
 public:
  explicit UnavailableError(const std::string& what) : Error(what) {}
};

}  // namespace mop
