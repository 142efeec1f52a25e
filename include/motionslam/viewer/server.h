// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// The viewer's HTTP + WebSocket server (Boost.Beast): serves the page from a folder, three.js from
/// Debian's libjs-three at /three/, and pushes a Scene's changes to every browser connected to
/// /ws as binary WebSocket frames. All of it runs on one thread of its own: when the scene has
/// changed, each browser whose previous update has been written gets everything since what it
/// last got; a slow browser gets fewer, larger updates (newest wins), nothing is queued for it,
/// and the producer (notify()) never waits.

#include <cstdint>
#include <memory>
#include <string>

#include "motionslam/viewer/scene.h"

namespace motionslam {
namespace viewer {

struct ServerOptions {
  std::string bind = "127.0.0.1";  ///< address to listen on (--viewer-bind)
  int port = 0;                    ///< TCP port; 0: any free port (see Server::port())
  std::string document_root;       ///< folder served at / (index.html, viewer.js, ...)
  /// Folder with three.min.js (build/) and examples/js/controls/OrbitControls.js.
  std::string three_dir = "/usr/share/javascript/three";
  double max_rate_hz = 10;  ///< at most this many updates a second per client
  /// Throws Error naming the bad field (port range, missing folders, rate).
  void validate() const;
};

struct ServerStats {
  uint64_t clients_connected = 0;  ///< ever
  uint64_t clients_now = 0;
  uint64_t updates_sent = 0, bytes_sent = 0;  ///< all clients
};

/// The folder of the viewer page in the source tree or the installed share folder ("" when
/// neither exists).
std::string default_page_dir();

class Server {
 public:
  /// Starts listening. Throws Error when the address or port cannot be used.
  Server(const Scene& scene, const ServerOptions& options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  int port() const;
  /// http://BIND:PORT/
  std::string url() const;
  /// The scene changed: wakes the clients' senders (cheap; never blocks on a client).
  void notify();
  ServerStats stats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace viewer
}  // namespace motionslam
