// The one place the server includes Boost.Asio, with what Boost 1.74's coroutines need first.
#pragma once

#include <utility>  // Boost 1.74's awaitable headers use std::exchange without including it

#include <boost/asio.hpp>
#include <boost/asio/awaitable.hpp>
#include <boost/asio/co_spawn.hpp>
#include <boost/asio/detached.hpp>
#include <boost/asio/redirect_error.hpp>
#include <boost/asio/use_awaitable.hpp>

namespace drm1::server {
namespace asio = boost::asio;
using tcp = boost::asio::ip::tcp;
}  // namespace drm1::server
