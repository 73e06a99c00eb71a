// SPDX-License-Identifier: MIT
// libserialport transport and port enumeration, for real serial ports.
#include <libserialport.h>

#include "headkit/device/transport.hpp"

namespace headkit::device {
namespace {

std::string last_error() {
  char* m = sp_last_error_message();
  std::string s = m != nullptr ? m : "unknown error";
  sp_free_error_message(m);
  return s;
}

// The OS's error number behind a failure (libserialport has one only for SP_ERR_FAIL).
int os_error_of(sp_return r) { return r == SP_ERR_FAIL ? sp_last_error_code() : 0; }

std::string text(const char* s) { return s != nullptr ? s : ""; }

class SerialPortTransport : public Transport {
 public:
  SerialPortTransport(const std::string& name, int baud, FlowControl flow) : name_(name) {
    if (const sp_return r = sp_get_port_by_name(name.c_str(), &port_); r != SP_OK) {
      const int code = os_error_of(r);
      throw PortUnavailable(name, "no such serial port (" + last_error() + ")", code);
    }
    if (const sp_return r = sp_open(port_, SP_MODE_READ_WRITE); r != SP_OK) {
      const int code = os_error_of(r);
      const std::string e = last_error();
      sp_free_port(port_);
      throw PortUnavailable(name, e, code);
    }
    const sp_flowcontrol f = flow == FlowControl::rts_cts    ? SP_FLOWCONTROL_RTSCTS
                             : flow == FlowControl::xon_xoff ? SP_FLOWCONTROL_XONXOFF
                                                             : SP_FLOWCONTROL_NONE;
    if (sp_set_baudrate(port_, baud) != SP_OK || sp_set_bits(port_, 8) != SP_OK ||
        sp_set_parity(port_, SP_PARITY_NONE) != SP_OK || sp_set_stopbits(port_, 1) != SP_OK ||
        sp_set_flowcontrol(port_, f) != SP_OK) {
      const int code = sp_last_error_code();  // the failing call's errno, if it had one
      const std::string e = last_error();
      sp_close(port_);
      sp_free_port(port_);
      throw PortUnavailable(name, "cannot configure it for " + std::to_string(baud) + " baud: " + e, code);
    }
  }
  ~SerialPortTransport() override {
    sp_close(port_);
    sp_free_port(port_);
  }

  std::size_t read(uint8_t* buffer, std::size_t size, int timeout_ms) override {
    const sp_return r = sp_blocking_read_next(port_, buffer, size, static_cast<unsigned>(timeout_ms));
    if (r < 0) throw DeviceLost(name_ + ": " + last_error());
    return static_cast<std::size_t>(r);
  }
  void write(const uint8_t* bytes, std::size_t size) override {
    const sp_return r = sp_blocking_write(port_, bytes, size, 1000);
    if (r < 0 || static_cast<std::size_t>(r) != size) throw DeviceLost(name_ + ": write failed: " + last_error());
  }
  const std::string& name() const override { return name_; }

 private:
  std::string name_;
  sp_port* port_ = nullptr;
};

}  // namespace

std::vector<PortInfo> list_ports() {
  std::vector<PortInfo> out;
  sp_port** ports = nullptr;
  if (sp_list_ports(&ports) != SP_OK) return out;
  for (sp_port** p = ports; *p != nullptr; ++p) {
    PortInfo info;
    info.name = text(sp_get_port_name(*p));
    info.description = text(sp_get_port_description(*p));
    if (sp_get_port_transport(*p) == SP_TRANSPORT_USB) {
      sp_get_port_usb_vid_pid(*p, &info.usb_vid, &info.usb_pid);
      info.manufacturer = text(sp_get_port_usb_manufacturer(*p));
      info.serial_number = text(sp_get_port_usb_serial(*p));
    }
    out.push_back(info);
  }
  sp_free_port_list(ports);
  return out;
}

std::unique_ptr<Transport> open_serial_port(const std::string& name, int baud, FlowControl flow) {
  return std::make_unique<SerialPortTransport>(name, baud, flow);
}

}  // namespace headkit::device
