// A failed SDO transfer as fields you can act on: which node, which object,
// which direction, how it failed and the CiA 301 abort code; what() is the
// same as a sentence ("node 2: SDO upload 0x6076:00 (motor rated torque):
// aborted by the drive with 0x06020000 (object does not exist ...)").
#pragma once
#include "lindelta/error.hpp"
#include <cstdint>
#include <stdexcept>
#include <string>

namespace lindelta::canopen {

enum class SdoFailure : std::uint8_t {
  AbortedByDrive,  // the server aborted: abort_code() says why
  BadAnswer,       // the master aborted an answer it could not accept (abort_code() is the one it sent)
  Timeout,         // no answer within bus.sdo_timeout (the master sent abort 0x05040000)
  BadLength,       // the uploaded value has a size the caller cannot use
  SendFailed,      // the bus refused the request (an error, or a full buffer for the whole timeout)
  ReceiveFailed,   // the bus failed while waiting for the answer
};
const char* to_string(SdoFailure f) noexcept;

enum class SdoDirection : std::uint8_t { Upload, Download };

class SdoError : public Error {
 public:
  SdoError(int node, std::uint16_t index, std::uint8_t subindex, SdoDirection direction, SdoFailure failure,
           std::uint32_t abort_code, const std::string& text)
      : Error(ErrorKind::Bus, text), node_(node), index_(index), sub_(subindex), dir_(direction), failure_(failure),
        abort_(abort_code) {}

  int node() const noexcept { return node_; }
  std::uint16_t index() const noexcept { return index_; }
  std::uint8_t subindex() const noexcept { return sub_; }
  SdoDirection direction() const noexcept { return dir_; }
  SdoFailure failure() const noexcept { return failure_; }
  std::uint32_t abort_code() const noexcept { return abort_; }  // 0 for send/receive/length failures

 private:
  int node_;
  std::uint16_t index_;
  std::uint8_t sub_;
  SdoDirection dir_;
  SdoFailure failure_;
  std::uint32_t abort_;
};

}  // namespace lindelta::canopen
