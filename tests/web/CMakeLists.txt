# The browser application (web/): its modules' unit tests under node (label `web`), and the
# landing watched in headless Chromium against a drm1-server (label `browser`). Both need
# `make web` first (npm ci from web/package-lock.json, then the build); the browser test needs
# Debian's chromium. A tree without web/ (the Docker build's context) registers neither.
if(NOT EXISTS ${PROJECT_SOURCE_DIR}/web/package.json)
  return()
endif()
find_program(DRM1_NODE node REQUIRED)

file(GLOB DRM1_WEB_UNIT_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/web/test/unit/*.test.mjs)
add_test(NAME Web.Unit COMMAND ${DRM1_NODE} --test ${DRM1_WEB_UNIT_TESTS}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/web)
set_tests_properties(Web.Unit PROPERTIES LABELS web TIMEOUT 60)

add_test(NAME Web.BrowserLanding COMMAND ${DRM1_NODE} test/browser/landing.test.mjs
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/web)
# The test bounds itself at 240 s (node:test's timeout) and each wait inside it far below that.
set_tests_properties(Web.BrowserLanding PROPERTIES LABELS browser TIMEOUT 300
                     ENVIRONMENT "DRM1_SERVER_BINARY=$<TARGET_FILE:drm1-server>")

add_test(NAME Web.BrowserUsers COMMAND ${DRM1_NODE} test/browser/users.test.mjs
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/web)
set_tests_properties(Web.BrowserUsers PROPERTIES LABELS browser TIMEOUT 150
                     ENVIRONMENT "DRM1_SERVER_BINARY=$<TARGET_FILE:drm1-server>")
