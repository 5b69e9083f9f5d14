# SPDX-License-Identifier: Apache-2.0
# adom-server image: built on Debian bookworm, run on bookworm-slim with only the runtime
# libraries, as a non-root user. Build: scripts/build-image (podman), or
#   docker build -f docker/Dockerfile -t adom .
ARG BUILD_BASE=debian:bookworm
ARG RUNTIME_BASE=debian:bookworm-slim

FROM ${BUILD_BASE} AS build
# scripts/setup first, alone, so the package layer is cached across source changes.
COPY scripts/setup /src/scripts/setup
RUN bash /src/scripts/setup --for-image && apt-get clean && rm -rf /var/lib/apt/lists/*
COPY . /src
# The second run checks src/view's npm packages (three.js, embedded into adom view's page),
# which scripts/build-image put into the build context; npm ci only where they are missing.
RUN bash /src/scripts/setup --for-image
RUN cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF -DADOM_BENCH=OFF \
 && cmake --build /build --target adom_cli adom_server adom_client adom_plugin_top_first \
 && install -D -m 755 /build/src/adom /out/bin/adom \
 && install -D -m 755 /build/server/adom-server /out/bin/adom-server \
 && install -D -m 755 /build/client/adom-client /out/bin/adom-client \
 && install -D -m 644 /build/plugins/top_first.so /out/lib/adom/plugins/top_first.so \
 && strip /out/bin/* \
 && mkdir -p /out/share/adom \
 && bash /src/scripts/runtime-packages /out/bin/* /out/lib/adom/plugins/*.so \
      > /out/share/adom/runtime-packages.txt

FROM ${RUNTIME_BASE}
# The packages of every library the binaries need, as the build stage found them
# (scripts/runtime-packages), not a list typed here.
COPY --from=build /out/share/adom/runtime-packages.txt /tmp/runtime-packages.txt
RUN apt-get update \
 && xargs -a /tmp/runtime-packages.txt apt-get install -y --no-install-recommends \
 && rm /tmp/runtime-packages.txt \
 && apt-get clean && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --home-dir /var/lib/adom --create-home adom
COPY --from=build /out/ /usr/local/
USER adom
WORKDIR /var/lib/adom
EXPOSE 50051
STOPSIGNAL SIGTERM
HEALTHCHECK --interval=10s --timeout=5s --start-period=5s \
  CMD ["adom-client", "--server", "127.0.0.1:50051", "--timeout", "3", "health"]
ENTRYPOINT ["adom-server", "--listen", "0.0.0.0:50051", "--plugin-dir", "/usr/local/lib/adom/plugins"]
