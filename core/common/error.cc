#include "core/common/error.h"

namespace apprentice {

std::string_view ErrorCodeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument: return "invalid argument";
    case ErrorCode::kConfig: return "config error";
    case ErrorCode::kDataFile: return "data file error";
    case ErrorCode::kDds: return "DDS error";
    case ErrorCode::kTimeout: return "timeout";
    case ErrorCode::kLayoutMismatch: return "layout mismatch";
    case ErrorCode::kCorrupt: return "corrupt data";
    case ErrorCode::kIo: return "I/O error";
    case ErrorCode::kModel: return "model error";
    case ErrorCode::kInternal: return "internal error";
  }
  return "unknown error";
}

int ExitCodeFor(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument:
    case ErrorCode::kConfig:
    case ErrorCode::kDataFile:
    case ErrorCode::kModel:
      return 2;
    default:
      return 1;
  }
}

}  // namespace apprentice
