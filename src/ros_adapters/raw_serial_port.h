// The serial line both bridges speak their binary protocols over: 8 data bits, no parity, one
// stop bit, no flow control, and a raw tty (no CR/LF translation, no echo, no signals from
// 0x03, reads that return at the first byte). Asio opens ports raw already; cfmakeraw states
// it, since a port left cooked by another program ends frames in "\n". The baud rate is set by
// the caller, which answers a refused rate in its own way; it is kept here.
#pragma once

#include <termios.h>

#include <boost/asio/serial_port.hpp>
#include <boost/system/error_code.hpp>

#include <cerrno>

namespace pole_quad {
namespace nodelets_ros {

inline void makeRaw8N1(boost::asio::serial_port& port, boost::system::error_code& ec) {
  using boost::asio::serial_port_base;
  if (!ec) port.set_option(serial_port_base::character_size(8), ec);
  if (!ec) port.set_option(serial_port_base::parity(serial_port_base::parity::none), ec);
  if (!ec) port.set_option(serial_port_base::stop_bits(serial_port_base::stop_bits::one), ec);
  if (!ec)
    port.set_option(serial_port_base::flow_control(serial_port_base::flow_control::none), ec);
  termios tio;
  if (ec || ::tcgetattr(port.native_handle(), &tio) != 0) return;
  const speed_t ispeed = cfgetispeed(&tio), ospeed = cfgetospeed(&tio);
  ::cfmakeraw(&tio);
  cfsetispeed(&tio, ispeed);
  cfsetospeed(&tio, ospeed);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cc[VMIN] = 1;
  tio.c_cc[VTIME] = 0;
  if (::tcsetattr(port.native_handle(), TCSANOW, &tio) != 0) {
    ec = boost::system::error_code(errno, boost::system::system_category());
  }
  ::tcflush(port.native_handle(), TCIOFLUSH);
}

}  // namespace nodelets_ros
}  // namespace pole_quad
