openapi: 3.0.3
info:
  title: topomatch retrieval API
  version: 0.1.0
  description: >
    Deformable 3D model retrieval by topological and geometric similarity
    (Tam, Lau & Ngo, CGI 2004). Every error is
    {"error": {"code", "message"}} with a code from docs/api.md. Every GET
    path also answers HEAD: the same status and headers, no body. A query
    parameter given twice is a 400. A request whose framing two HTTP parsers
    could read differently (a Transfer-Encoding other than exactly chunked,
    Transfer-Encoding with Content-Length, obsolete line folding) is a 400
    and the connection is closed.
servers:
  - url: http://127.0.0.1:8080
paths:
  /api/v1/search:
    post:
      summary: Rank the stored models against an uploaded mesh
      parameters:
        - $ref: '#/components/parameters/k'
        - $ref: '#/components/parameters/wt'
        - $ref: '#/components/parameters/ws'
        - $ref: '#/components/parameters/method'
        - $ref: '#/components/parameters/explain'
        - $ref: '#/components/parameters/exact'
        - $ref: '#/components/parameters/candidates'
        - $ref: '#/components/parameters/expand'
        - $ref: '#/components/parameters/diffuse'
        - $ref: '#/components/parameters/format'
      requestBody:
        $ref: '#/components/requestBodies/Mesh'
      responses:
        '200':
          description: The query's summary and the ranked results
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/SearchResult'
        '400': {$ref: '#/components/responses/Error'}
        '409': {$ref: '#/components/responses/Error'}
        '413': {$ref: '#/components/responses/QueryTooLarge'}
        '415': {$ref: '#/components/responses/Error'}
        '422': {$ref: '#/components/responses/UnusableQuery'}
        '431': {$ref: '#/components/responses/HeadersTooLarge'}
        '503': {$ref: '#/components/responses/Busy'}
  /api/v1/models/{id}/similar:
    get:
      summary: Rank the stored models against a stored model (itself left out)
      parameters:
        - $ref: '#/components/parameters/id'
        - $ref: '#/components/parameters/k'
        - $ref: '#/components/parameters/wt'
        - $ref: '#/components/parameters/ws'
        - $ref: '#/components/parameters/method'
        - $ref: '#/components/parameters/explain'
        - $ref: '#/components/parameters/exact'
        - $ref: '#/components/parameters/candidates'
        - $ref: '#/components/parameters/expand'
        - $ref: '#/components/parameters/diffuse'
      responses:
        '200':
          description: The query model and the ranked results
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/SearchResult'
        '400': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
        '409': {$ref: '#/components/responses/Error'}
        '431': {$ref: '#/components/responses/HeadersTooLarge'}
        '503': {$ref: '#/components/responses/Busy'}
  /api/v1/describe:
    post:
      summary: The descriptor of an uploaded mesh, stored nowhere
      parameters:
        - $ref: '#/components/parameters/format'
      requestBody:
        $ref: '#/components/requestBodies/Mesh'
      responses:
        '200':
          description: Mesh report, topological points with their spectral signatures, the spectral descriptor and the D2 histogram
          content:
            application/json:
              schema: {type: object}
        '400': {$ref: '#/components/responses/Error'}
        '413': {$ref: '#/components/responses/QueryTooLarge'}
        '415': {$ref: '#/components/responses/Error'}
        '422': {$ref: '#/components/responses/UnusableQuery'}
        '431': {$ref: '#/components/responses/HeadersTooLarge'}
        '503': {$ref: '#/components/responses/Busy'}
  /api/v1/mesh:
    post:
      summary: A compact copy of an uploaded mesh for display, stored nowhere
      description: >
        The mesh read and repaired as a search reads it, simplified to at most about
        max_vertices vertices (the kept vertices are not moved), in the binary form of
        docs/api.md (application/vnd.topomatch.mesh). Cache-Control no-store.
      parameters:
        - $ref: '#/components/parameters/max_vertices'
        - $ref: '#/components/parameters/format'
      requestBody:
        $ref: '#/components/requestBodies/Mesh'
      responses:
        '200':
          description: The display mesh
          content:
            application/vnd.topomatch.mesh:
              schema: {type: string, format: binary}
        '400': {$ref: '#/components/responses/Error'}
        '413': {$ref: '#/components/responses/Error'}
        '415': {$ref: '#/components/responses/Error'}
        '422': {$ref: '#/components/responses/Error'}
        '431': {$ref: '#/components/responses/HeadersTooLarge'}
        '503': {$ref: '#/components/responses/Busy'}
  /api/v1/models:
    get:
      summary: A page of the stored models, ascending id
      parameters:
        - {name: offset, in: query, schema: {type: integer, minimum: 0, default: 0}}
        - {name: limit, in: query, schema: {type: integer, minimum: 1, maximum: 1000, default: 50}}
        - {name: label, in: query, schema: {type: string}, description: only models with exactly this label}
        - {name: after, in: query, schema: {type: integer, minimum: 0, default: 0}, description: 'only ids above this one: the previous page''s next_after'}
        - {name: name, in: query, schema: {type: string}, description: 'only models whose name contains this, ASCII case-insensitive (no wildcards); empty: no filter'}
      responses:
        '200':
          description: The page and the total matching the filter
          content:
            application/json:
              schema:
                type: object
                properties:
                  models: {type: array, items: {$ref: '#/components/schemas/ModelSummary'}}
                  total: {type: integer}
                  offset: {type: integer}
                  limit: {type: integer}
                  next_after: {type: [integer, 'null'], description: the last id of a full page (the next page's after); null after the last page}
        '400': {$ref: '#/components/responses/Error'}
        '431': {$ref: '#/components/responses/HeadersTooLarge'}
  /api/v1/labels:
    get:
      summary: Every label of the collection with its model count
      responses:
        '200':
          description: 'By label (bytewise), the unlabelled models last with label null'
          content:
            application/json:
              schema:
                type: object
                properties:
                  labels:
                    type: array
                    items:
                      type: object
                      properties:
                        label: {type: string, nullable: true}
                        models: {type: integer}
        '400': {$ref: '#/components/responses/Error'}
        '431': {$ref: '#/components/responses/HeadersTooLarge'}
  /api/v1/models/{id}:
    get:
      summary: One model's metadata, mesh report and topological points
      parameters:
        - $ref: '#/components/parameters/id'
      responses:
        '200':
          description: The model
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Model'}
        '400': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
        '431': {$ref: '#/components/responses/HeadersTooLarge'}
  /api/v1/models/{id}/mesh:
    get:
      summary: A compact copy of a stored model's mesh for display
      description: >
        As POST /api/v1/mesh, from the stored mesh bytes. ETag (the bytes' hash and the
        size asked for) with Cache-Control no-cache: If-None-Match answers 304.
      parameters:
        - $ref: '#/components/parameters/id'
        - $ref: '#/components/parameters/max_vertices'
        - {name: If-None-Match, in: header, schema: {type: string}}
      responses:
        '200':
          description: The display mesh
          headers:
            ETag: {schema: {type: string}}
          content:
            application/vnd.topomatch.mesh:
              schema: {type: string, format: binary}
        '304':
          description: The copy the client holds is current
        '400': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
        '422': {$ref: '#/components/responses/Error'}
        '431': {$ref: '#/components/responses/HeadersTooLarge'}
        '503': {$ref: '#/components/responses/Busy'}
  /api/v1/admin/models:
    post:
      summary: Ingest an uploaded mesh (admin)
      security: [{bearer: []}]
      parameters:
        - {name: name, in: query, schema: {type: string}, description: 'default: the uploaded file name, else upload-<sha256 prefix>'}
        - {name: label, in: query, schema: {type: string}}
        - $ref: '#/components/parameters/format'
      requestBody:
        $ref: '#/components/requestBodies/Mesh'
      responses:
        '201':
          description: The new model (existed = false)
          content:
            application/json:
              schema: {$ref: '#/components/schemas/IngestResult'}
        '200':
          description: The model already stored with identical bytes (existed = true)
          content:
            application/json:
              schema: {$ref: '#/components/schemas/IngestResult'}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
        '413': {$ref: '#/components/responses/Error'}
        '415': {$ref: '#/components/responses/Error'}
        '422': {$ref: '#/components/responses/Error'}
        '431': {$ref: '#/components/responses/HeadersTooLarge'}
        '503': {$ref: '#/components/responses/Busy'}
        '507': {$ref: '#/components/responses/DiskFull'}
  /api/v1/admin/models/{id}:
    delete:
      summary: Remove a model with its descriptors and mesh bytes (admin)
      security: [{bearer: []}]
      parameters:
        - $ref: '#/components/parameters/id'
      responses:
        '200':
          description: '{"id": .., "removed": true}'
          content:
            application/json:
              schema: {type: object}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
        '431': {$ref: '#/components/responses/HeadersTooLarge'}
        '507': {$ref: '#/components/responses/DiskFull'}
  /api/v1/healthz:
    get:
      summary: Liveness and the number of stored models
      responses:
        '200':
          description: '{"status": "ok", "models": N}'
          content:
            application/json:
              schema: {type: object}
        '400': {$ref: '#/components/responses/Error'}
        '431': {$ref: '#/components/responses/HeadersTooLarge'}
  /api/v1/metrics:
    get:
      summary: Prometheus text exposition (version 0.0.4)
      responses:
        '200':
          description: Counters, histograms and gauges
          content:
            text/plain:
              schema: {type: string}
        '400': {$ref: '#/components/responses/Error'}
        '431': {$ref: '#/components/responses/HeadersTooLarge'}
components:
  securitySchemes:
    bearer: {type: http, scheme: bearer}
  parameters:
    id: {name: id, in: path, required: true, schema: {type: integer, minimum: 1}}
    k: {name: k, in: query, schema: {type: integer, minimum: 1, maximum: 1000, default: 10}}
    wt: {name: wt, in: query, description: W_t of section 4, schema: {type: number, minimum: 0, maximum: 1, default: 0.5}}
    ws: {name: ws, in: query, description: W_s of section 4, schema: {type: number, minimum: 0, maximum: 1, default: 0.5}}
    method: {name: method, in: query, description: 'spectral (the default), paper (topo is its former name), shapedna or d2', schema: {type: string, enum: [spectral, paper, topo, shapedna, d2], default: spectral}}
    exact: {name: exact, in: query, description: 'rank every stored model rather than re-rank the prefilter''s candidates (1/true/yes/on or 0/false/no/off)', schema: {type: boolean, default: false}}
    diffuse: {name: diffuse, in: query, description: 'spectral method: rank by the collection, a walk over the stored models'' nearest-neighbour graph (boolean like expand; docs/api.md)', schema: {type: boolean, default: true}}
    expand: {name: expand, in: query, description: 'spectral method: query expansion by the nearest stored model (1/true/yes/on or 0/false/no/off; docs/api.md)', schema: {type: boolean, default: true}}
    candidates: {name: candidates, in: query, description: 'candidates the spectral prefilter gives this search to re-rank exactly (default the server''s --candidates)', schema: {type: integer, minimum: 10, maximum: 10000}}
    explain: {name: explain, in: query, description: 'add each result''s point pairs (methods spectral and paper; 1/true/yes/on or 0/false/no/off)', schema: {type: boolean, default: false}}
    max_vertices: {name: max_vertices, in: query, description: 'vertices of the display copy at most (about: simplification keeps the topology); from 4 up to --max-vertices', schema: {type: integer, minimum: 4, default: 20000}}
    format: {name: format, in: query, description: 'mesh format; default: Content-Type, file name, then sniffed', schema: {type: string, enum: [off, obj, ply, stl]}}
  requestBodies:
    Mesh:
      required: true
      content:
        application/octet-stream:
          schema: {type: string, format: binary}
        model/stl:
          schema: {type: string, format: binary}
        model/obj:
          schema: {type: string, format: binary}
        model/off:
          schema: {type: string, format: binary}
        model/x-ply:
          schema: {type: string, format: binary}
        multipart/form-data:
          schema:
            type: object
            properties:
              mesh: {type: string, format: binary, description: 'the file field (also accepted: "file", or any part with a filename)'}
  responses:
    Error:
      description: An error
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    HeadersTooLarge:
      description: >
        The request line and headers are over --max-header-bytes, or there are more than
        --max-header-count header fields (code headers_too_large); the connection is closed
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    QueryTooLarge:
      description: >
        The body is over --max-body-bytes (body_too_large), or the mesh has more vertices or faces than
        a search, describe or mesh upload may have, --max-query-vertices / --max-query-faces
        (mesh_too_large; the message names the limit). Smaller meshes over
        --query-simplify-vertices are simplified, not refused.
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    UnusableQuery:
      description: >
        The mesh is unreadable or unusable (the reader's code and reason), or its extraction used up the
        CPU-time budget of --query-cpu-ms (budget_exceeded; the message names the budget)
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    DiskFull:
      description: The disk holding the database has no room for the write (code disk_full); DELETE still works
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    Busy:
      description: The worker queue is full (code busy) or another process holds the database lock (code database_busy); retry after Retry-After seconds
      headers:
        Retry-After: {schema: {type: integer}}
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
  schemas:
    Error:
      type: object
      properties:
        error:
          type: object
          properties:
            code: {type: string}
            message: {type: string}
    ModelSummary:
      type: object
      properties:
        id: {type: integer}
        name: {type: string}
        label: {type: string, nullable: true}
        format: {type: string}
        sha256: {type: string}
        vertices: {type: integer}
        faces: {type: integer}
        created: {type: string, description: 'UTC, ISO 8601 with milliseconds'}
        has_mesh: {type: boolean}
    Model:
      allOf:
        - $ref: '#/components/schemas/ModelSummary'
        - type: object
          properties:
            metadata: {type: object, description: 'what ingest recorded: {"source": "http", "filename"} or {"source": "cli", "path"} (relative to the folder named to ingest)'}
            mesh: {type: object, description: 'the mesh report: the file as read, the surface described, repairs, warnings and surface (described: as read / wrapped / refined, wrapped_parts, wrap_alpha, wrap_offset, refined_from)'}
            maxima: {type: integer}
            saddles: {type: integer}
            points: {type: array, items: {type: object}}
    IngestResult:
      allOf:
        - $ref: '#/components/schemas/ModelSummary'
        - type: object
          properties:
            existed: {type: boolean}
    Hit:
      type: object
      properties:
        id: {type: integer}
        name: {type: string}
        label: {type: string, nullable: true}
        score: {type: number, minimum: 0, maximum: 1}
        direct: {type: number, minimum: 0, maximum: 1, description: 'spectral method only: the score of the query alone, before query expansion and diffusion'}
        via:
          type: array
          description: 'spectral method only: the stored models that carried most of a diffused score (at most three)'
          items: {type: object, properties: {id: {type: integer}, name: {type: string}}}
        affine: {type: boolean, description: 'spectral method only: the terms are those of the two models'' affine-normalised copies (a stretched or sheared likeness)'}
        terms:
          type: object
          description: 'per-term scores: spectral {spectrum, shapedna, hks, shape, points}; paper {saddles, maxima}; others none'
          additionalProperties: {type: number}
        saddle_score: {type: number, description: paper method only}
        maximum_score: {type: number, description: paper method only}
        pairs: {type: array, items: {type: object}, description: with explain=1 only}
    SearchResult:
      type: object
      properties:
        query: {type: object, description: 'POST /search: the mesh report, maxima, saddles, read_ms, extraction_ms and points (the query''s topological points, always); /similar: id, name, label'}
        method: {type: string}
        expand: {type: boolean, description: 'spectral method only: whether query expansion was asked for (with no other stored model it changes nothing)'}
        diffused: {type: boolean, description: 'spectral method only: whether the results were ranked by the collection (diffuse on and the server keeps the graph)'}
        prefiltered: {type: boolean, description: 'the results are the exact ranking of the prefilter''s candidates (spectral method, large collections, exact not set)'}
        results: {type: array, items: {$ref: '#/components/schemas/Hit'}}
        took_ms: {type: number}
