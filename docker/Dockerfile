# topomatch: multi-stage build on Debian bookworm.
#   make image          (podman or docker; makes the Debian base images when
#                        no registry has them: docker/base-images.sh)
#   docker build -f docker/Dockerfile -t topomatch .   (where a registry is reachable)
# The build stage installs docker/packages-build.txt, the same list `make setup`
# uses, so there is one source of truth for dependencies.

FROM debian:bookworm AS build
# npm installs three.js, which the build embeds in the binary with the page
# (web/); Debian's nodejs and npm are enough for that, and exist only here.
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends make ca-certificates nodejs npm \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN ./.ci/install-packages docker/packages-build.txt && rm -rf /var/lib/apt/lists/*
# The host's certificate authorities, where a build gets them as the secret
# `hostca` (docker/build-image.sh passes its bundle): npm reaches its registry
# over TLS, through whatever the host trusts (an intercepting proxy's CA
# included). Absent, node warns and uses its own.
RUN --mount=type=secret,id=hostca NODE_EXTRA_CA_CERTS=/run/secrets/hostca ./.ci/install-web web --omit=dev
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DTOPOMATCH_BUILD_TESTS=OFF -DTOPOMATCH_REQUIRE_WEB=ON \
    && cmake --build /build -j "$(nproc)" --target topomatch && strip /build/server/topomatch

FROM debian:bookworm-slim AS runtime
COPY docker/packages-runtime.txt /tmp/packages-runtime.txt
RUN apt-get update -qq \
    && grep -v '^\s*#' /tmp/packages-runtime.txt | xargs apt-get install -y -qq --no-install-recommends \
    && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /tmp/packages-runtime.txt /usr/share/doc /usr/share/man
RUN useradd --system --uid 10001 --home-dir /var/lib/topomatch --create-home topomatch \
    && mkdir -p /data && chown topomatch:topomatch /data
COPY --from=build /build/server/topomatch /usr/local/bin/topomatch
USER topomatch
VOLUME ["/data"]
EXPOSE 8080
# A new volume starts a new database (TOPOMATCH_CREATE); elsewhere serve
# refuses a missing one.
ENV TOPOMATCH_DB=/data/models.db \
    TOPOMATCH_CREATE=1 \
    TOPOMATCH_HOST=0.0.0.0 \
    TOPOMATCH_PORT=8080
# On the port the server listens on (TOPOMATCH_PORT moves it, host networking needs that).
HEALTHCHECK --interval=30s --timeout=5s --start-period=10s --retries=3 \
    CMD curl -fsS "http://127.0.0.1:${TOPOMATCH_PORT}/api/v1/healthz" || exit 1
ENTRYPOINT ["/usr/local/bin/topomatch"]
CMD ["serve"]
