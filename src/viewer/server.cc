// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The viewer's server on Boost.Beast (HTTP and WebSocket) over Boost.Asio, all of it on one
// thread ("ms-viewer-http") running an io_context: accepting, serving files, and one WebSocket
// session per browser. CivetWeb (Debian's libcivetweb) was tried first and dropped: its worker
// threads have a fixed 100 KB stack, and in a process that links Ceres, libquadmath (through
// libgfortran) registers printf hooks that send every printf down glibc's slow path, whose stack
// use overflows those threads on the first response header.
#include "motionslam/viewer/server.h"

#include <pthread.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "motionslam/core/error.h"
#include "motionslam/core/text.h"

namespace motionslam {
namespace viewer {
namespace fs = std::filesystem;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using error_code = beast::error_code;

void ServerOptions::validate() const {
  if (port < 0 || port > 65535) throw Error(cat("viewer port ", port, " is outside [0, 65535]"));
  if (bind.empty()) throw Error("viewer bind address is empty");
  std::error_code ec;
  if (!fs::is_regular_file(fs::path(document_root) / "index.html", ec))
    throw Error(cat("viewer page folder '", document_root, "' has no index.html"));
  if (!fs::is_regular_file(fs::path(three_dir) / "build/three.min.js", ec))
    throw Error(cat("three.js not found in '", three_dir,
                    "' (install Debian's libjs-three: scripts/setup_deps.sh)"));
  if (!(max_rate_hz > 0)) throw Error(cat("viewer max rate ", max_rate_hz, " Hz must be > 0"));
}

std::string default_page_dir() {
  std::error_code ec;
  for (const char* d : {MOTIONSLAM_SOURCE_VIEWER_PAGE_DIR, MOTIONSLAM_INSTALL_VIEWER_PAGE_DIR})
    if (*d && fs::is_regular_file(fs::path(d) / "index.html", ec)) return d;
  return "";
}

namespace {

const char* mime_type(const fs::path& p) {
  const std::string e = p.extension().string();
  if (e == ".html") return "text/html; charset=utf-8";
  if (e == ".js") return "application/javascript";
  if (e == ".css") return "text/css";
  if (e == ".png") return "image/png";
  if (e == ".json") return "application/json";
  return "application/octet-stream";
}

}  // namespace

class WsSession;

struct Server::Impl {
  // Counters first: they outlive the io_context, whose destruction may destroy sessions.
  std::atomic<uint64_t> connected{0}, now{0}, updates{0}, bytes{0};
  std::atomic<bool> notify_posted{false};
  const Scene& scene;
  ServerOptions o;
  std::chrono::duration<double> min_gap;
  net::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  std::vector<std::weak_ptr<WsSession>> sessions;  // io thread only
  int port = 0;
  std::thread thread;

  Impl(const Scene& s, const ServerOptions& opt)
      : scene(s), o(opt), min_gap(1.0 / opt.max_rate_hz) {}

  // The file for a request target ("" when there is none to serve).
  fs::path file_for(std::string target) const {
    target = target.substr(0, target.find_first_of("?#"));
    if (target == "/") target = "/index.html";
    if (target == "/three/three.min.js") return fs::path(o.three_dir) / "build/three.min.js";
    if (target == "/three/OrbitControls.js")
      return fs::path(o.three_dir) / "examples/js/controls/OrbitControls.js";
    if (target.empty() || target[0] != '/' || target.find("..") != std::string::npos ||
        target.find('\\') != std::string::npos)
      return {};
    const fs::path p = fs::path(o.document_root) / target.substr(1);
    std::error_code ec;
    return fs::is_regular_file(p, ec) ? p : fs::path();
  }

  void accept();
  void kick_all();
};

class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket socket, Server::Impl& d) : ws_(std::move(socket)), d_(d), timer_(d.ioc) {
    ++d_.connected;
    ++d_.now;
  }
  ~WsSession() { --d_.now; }

  void run(http::request<http::string_body> req) {
    beast::get_lowest_layer(ws_).expires_never();
    // Browsers only listen: no idle timeout (the TCP stack notices a vanished peer on write).
    websocket::stream_base::timeout t{std::chrono::seconds(30), websocket::stream_base::none(),
                                      false};
    ws_.set_option(t);
    ws_.binary(true);
    ws_.async_accept(req, [self = shared_from_this()](error_code ec) {
      if (ec) return;
      self->d_.sessions.push_back(self);
      self->read();
      self->kick();
    });
  }

  // The scene changed (io thread): write what this browser has not seen, unless a write is
  // under way (then once more after it) or the rate limit asks to wait.
  void kick() {
    if (closed_) return;
    if (writing_) {
      again_ = true;
      return;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < d_.min_gap) {
      if (!timer_armed_) {
        timer_armed_ = true;
        timer_.expires_at(
            last_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(d_.min_gap));
        timer_.async_wait([self = shared_from_this()](error_code ec) {
          self->timer_armed_ = false;
          if (!ec) self->kick();
        });
      }
      return;
    }
    out_ = d_.scene.encode_since(since_);
    if (out_.empty()) return;
    writing_ = true;
    last_ = now;
    ws_.async_write(net::buffer(out_), [self = shared_from_this()](error_code ec, size_t n) {
      self->writing_ = false;
      if (ec) {
        self->close();
        return;
      }
      ++self->d_.updates;
      self->d_.bytes += n;
      if (self->again_) {
        self->again_ = false;
        self->kick();
      }
    });
  }

  void close() {
    if (closed_) return;
    closed_ = true;
    timer_.cancel();
    error_code ec;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ec);
    beast::get_lowest_layer(ws_).socket().close(ec);
  }

 private:
  // Whatever the browser sends is read and dropped; a read error is the end of the session.
  void read() {
    ws_.async_read(in_, [self = shared_from_this()](error_code ec, size_t n) {
      if (ec) {
        self->close();
        return;
      }
      self->in_.consume(n);
      self->read();
    });
  }

  websocket::stream<beast::tcp_stream> ws_;
  Server::Impl& d_;
  net::steady_timer timer_;
  beast::flat_buffer in_;
  std::string out_;
  uint64_t since_ = 0;
  std::chrono::steady_clock::time_point last_{};
  bool writing_ = false, again_ = false, timer_armed_ = false, closed_ = false;
};

namespace {

// One HTTP connection: files (GET, HEAD), or the upgrade of /ws to a WebSocket session.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, Server::Impl& d) : stream_(std::move(socket)), d_(d) {}
  void run() { read(); }

 private:
  void read() {
    req_ = {};
    stream_.expires_after(std::chrono::seconds(60));
    http::async_read(stream_, buffer_, req_,
                     [self = shared_from_this()](error_code ec, size_t) { self->on_read(ec); });
  }

  void on_read(error_code ec) {
    if (ec) {
      stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
      return;
    }
    if (websocket::is_upgrade(req_)) {
      if (req_.target() == "/ws")
        std::make_shared<WsSession>(stream_.release_socket(), d_)->run(std::move(req_));
      return;
    }
    if (req_.method() != http::verb::get && req_.method() != http::verb::head) {
      reply_text(http::status::method_not_allowed, "only GET and HEAD");
      return;
    }
    const fs::path path = d_.file_for(std::string(req_.target()));
    http::file_body::value_type body;
    error_code fec;
    if (!path.empty()) body.open(path.c_str(), beast::file_mode::scan, fec);
    if (path.empty() || fec) {
      reply_text(http::status::not_found, "not found");
      return;
    }
    const auto size = body.size();
    auto res = std::make_shared<http::response<http::file_body>>(
        std::piecewise_construct, std::make_tuple(std::move(body)),
        std::make_tuple(http::status::ok, req_.version()));
    res->set(http::field::server, "motionslam viewer");
    res->set(http::field::content_type, mime_type(path));
    res->set(http::field::cache_control, "no-cache");
    res->content_length(size);
    res->keep_alive(req_.keep_alive());
    if (req_.method() == http::verb::head) {
      auto head =
          std::make_shared<http::response<http::empty_body>>(http::status::ok, req_.version());
      head->base() = res->base();
      write(head);
      return;
    }
    write(res);
  }

  void reply_text(http::status status, const std::string& text) {
    auto res = std::make_shared<http::response<http::string_body>>(status, req_.version());
    res->set(http::field::server, "motionslam viewer");
    res->set(http::field::content_type, "text/plain");
    res->body() = text;
    res->prepare_payload();
    res->keep_alive(req_.keep_alive());
    write(res);
  }

  template <class Response>
  void write(std::shared_ptr<Response> res) {
    http::async_write(stream_, *res, [self = shared_from_this(), res](error_code ec, size_t) {
      if (ec) return;
      if (!res->keep_alive()) {
        self->stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
        return;
      }
      self->read();
    });
  }

  beast::tcp_stream stream_;
  Server::Impl& d_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> req_;
};

}  // namespace

void Server::Impl::accept() {
  acceptor.async_accept(net::make_strand(ioc), [this](error_code ec, tcp::socket socket) {
    if (ec == net::error::operation_aborted) return;  // closed: the server stops
    if (!ec) std::make_shared<HttpSession>(std::move(socket), *this)->run();
    accept();
  });
}

void Server::Impl::kick_all() {
  notify_posted = false;
  std::vector<std::weak_ptr<WsSession>> alive;
  for (auto& w : sessions)
    if (auto s = w.lock()) {
      s->kick();
      alive.push_back(w);
    }
  sessions.swap(alive);
}

Server::Server(const Scene& scene, const ServerOptions& options)
    : impl_(std::make_unique<Impl>(scene, options)) {
  options.validate();
  Impl& d = *impl_;
  const std::string where = cat(options.bind, ":", options.port);
  try {
    const tcp::endpoint ep(net::ip::make_address(options.bind),
                           static_cast<unsigned short>(options.port));
    d.acceptor.open(ep.protocol());
    d.acceptor.set_option(net::socket_base::reuse_address(true));
    d.acceptor.bind(ep);
    d.acceptor.listen(net::socket_base::max_listen_connections);
    d.port = d.acceptor.local_endpoint().port();
  } catch (const boost::system::system_error& e) {
    throw Error(cat("viewer: cannot listen on ", where, ": ", e.code().message()));
  }
  d.accept();
  d.thread = std::thread([&d] {
    pthread_setname_np(pthread_self(), "ms-viewer-http");
    d.ioc.run();
  });
}

Server::~Server() {
  Impl& d = *impl_;
  net::post(d.ioc, [&d] {
    error_code ec;
    d.acceptor.close(ec);
    for (auto& w : d.sessions)
      if (auto s = w.lock()) s->close();
  });
  // Give the closes a moment to run, then stop whatever is left.
  for (int i = 0; i < 50 && d.now > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  d.ioc.stop();
  if (d.thread.joinable()) d.thread.join();
}

int Server::port() const {
  return impl_->port;
}

std::string Server::url() const {
  return cat("http://", impl_->o.bind, ":", impl_->port, "/");
}

void Server::notify() {
  Impl& d = *impl_;
  if (d.notify_posted.exchange(true)) return;  // one kick pending covers every change
  net::post(d.ioc, [&d] { d.kick_all(); });
}

ServerStats Server::stats() const {
  ServerStats s;
  s.clients_connected = impl_->connected;
  s.clients_now = impl_->now;
  s.updates_sent = impl_->updates;
  s.bytes_sent = impl_->bytes;
  return s;
}

}  // namespace viewer
}  // namespace motionslam
