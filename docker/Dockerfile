# topomatch: multi-stage build on Debian bookworm.
#   docker build -f docker/Dockerfile -t topomatch .
# The build stage runs the same commands as the Makefile (`make setup`, `make build`)
# from the same package list, so there is one source of truth for dependencies.

FROM debian:bookworm AS build
# npm installs three.js, which the build embeds in the binary with the page
# (web/); Debian's nodejs and npm are enough for that, and exist only here.
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends make ca-certificates nodejs npm \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN make setup WEB_NPM_ARGS=--omit=dev && rm -rf /var/lib/apt/lists/*
RUN make build BUILD=/build CMAKE_ARGS="-DTOPOMATCH_BUILD_TESTS=OFF -DTOPOMATCH_REQUIRE_WEB=ON"

FROM debian:bookworm-slim AS runtime
COPY docker/packages-runtime.txt /tmp/packages-runtime.txt
RUN apt-get update -qq \
    && grep -v '^\s*#' /tmp/packages-runtime.txt | xargs apt-get install -y -qq --no-install-recommends \
    && rm -rf /var/lib/apt/lists/* /tmp/packages-runtime.txt
RUN useradd --system --uid 10001 --home-dir /var/lib/topomatch --create-home topomatch \
    && mkdir -p /data && chown topomatch:topomatch /data
COPY --from=build /build/server/topomatch /usr/local/bin/topomatch
USER topomatch
VOLUME ["/data"]
EXPOSE 8080
ENV TOPOMATCH_DB=/data/models.db \
    TOPOMATCH_HOST=0.0.0.0 \
    TOPOMATCH_PORT=8080
HEALTHCHECK --interval=30s --timeout=5s --start-period=10s --retries=3 \
    CMD curl -fsS http://127.0.0.1:8080/api/v1/healthz || exit 1
ENTRYPOINT ["/usr/local/bin/topomatch"]
CMD ["serve"]
