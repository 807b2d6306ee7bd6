openapi: 3.1.0
info:
  title: photonfarm render service
  version: 0.1.0
  description: |
    Scenes are uploaded once (stored by content hash), jobs render them progressively on
    pulling workers, and clients follow a job's events as server-sent events.
    Every non-2xx answer has the Error body. Client routes need a client bearer token,
    worker routes a worker token: no token or an unknown one is 401, the other kind 403.
    Each client token belongs to a named client: jobs and scenes record the client that
    made them, and a client sees and acts on its own only (another client's job or scene
    answers 404, exactly like a missing one). An admin token sees every client's.
    Each worker token belongs to a named worker group (--worker-token NAME=TOKEN): a
    worker reaches only the leases of its group's workers and, while its group holds a
    live lease on one of a scene's jobs, that scene's file; another group's lease or
    scene answers 404 exactly like a missing one, another group's worker id in a lease
    request 422 unknown_worker. The admin revokes a group (POST
    /api/v1/worker-tokens/{name}/revoke): its tokens answer 401 from then on (also after
    a restart) and its workers' leases go back to the queue at once.
    Limits answer 429 (a client's active jobs) or 503 (the queue is full, the server is
    shutting down, or store_busy: another connection held the SQLite lock past the
    retries), all with Retry-After. A data directory that cannot be written (full,
    failing, read-only) answers writes with 507 insufficient_storage and Retry-After;
    the request changed nothing and reads are still served.
    The server also serves the browser client (the files of web/, or --web DIR) at "/"
    as static files; those are not API routes and are not listed here.
    Generated clients: this document is self-contained (every $ref local; RenderSettings
    is a copy of api/render_settings.schema.json) and every binary body or part is
    type: string, format: binary. openapi-python-client (0.29.1, driven end to end in CI
    by OpenApi.GeneratedPythonClientDrivesAJobAndABatch) knows no media types but JSON,
    text/* and application/octet-stream, so in its client a .glb is uploaded as an
    application/octet-stream File (the server reads it the same) and a zip is not
    offered; the image/png, image/x-exr, application/zip and model/gltf-binary answers
    are left untyped (read Response.content; with raise_on_unexpected_status their 200
    raises), unless its config's content_type_overrides maps them to
    application/octet-stream; getSceneFile parses every 200 as the .gltf JSON one, so a
    .glb's file is fetched raw; PUT /api/v1/leases/{id}/preview (image/png only) is not
    generated. 0.29.1 also leaves Unset unimported in uploadScene, whose required body
    has several media types (the generator's issue 1451): add it to that module's
    types import. docs/architecture.md, "Generated clients", has the details.
servers:
  - url: http://127.0.0.1:8080
security:
  - clientToken: []
tags:
  - name: scenes
  - name: jobs
  - name: batches
  - name: interactive
  - name: workers
  - name: health
paths:
  /api/v1/scenes:
    post:
      tags: [scenes]
      operationId: uploadScene
      summary: Upload a scene, validated by the engine's loader before it is accepted
      description: |
        A .glb (or a .gltf whose buffers and images are data URIs) as the body; or a .gltf
        with its files as multipart/form-data, one part named "file" per file whose
        filename is the file's path relative to the scene folder; or a zip of the .gltf and
        its files (one top folder allowed). A file set must hold exactly one .gltf or .glb;
        it is repacked into one self-contained .glb (format "glb"). A URI outside the
        upload is refused with 422 naming it. Zips are read as hostile: total inflated
        bytes, entry count and per-entry compression ratio are limited while inflating
        (413); "..", absolute paths, backslashes, drive letters, duplicate names,
        symbolic links and nested archives are refused (422).
      requestBody:
        required: true
        content:
          model/gltf-binary: {schema: {type: string, format: binary, contentMediaType: model/gltf-binary}}
          model/gltf+json: {schema: {$ref: '#/components/schemas/GltfDocument'}}
          application/octet-stream: {schema: {type: string, format: binary, contentMediaType: application/octet-stream}}
          application/zip: {schema: {type: string, format: binary, contentMediaType: application/zip}}
          multipart/form-data: {schema: {$ref: '#/components/schemas/SceneUpload'}}
      responses:
        '507': {$ref: '#/components/responses/InsufficientStorage'}
        '201': {description: Stored, content: {application/json: {schema: {$ref: '#/components/schemas/Scene'}}}}
        '200': {description: 'Already stored (same content hash, or the same file set)', content: {application/json: {schema: {$ref: '#/components/schemas/Scene'}}}}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
        '413': {$ref: '#/components/responses/Error'}
        '422': {$ref: '#/components/responses/Error'}
        '503': {$ref: '#/components/responses/Unavailable'}
    get:
      tags: [scenes]
      operationId: listScenes
      summary: The scenes this client uploaded (every client's with the admin token), newest first
      parameters:
        - {name: limit, in: query, schema: {type: integer, minimum: 1, maximum: 100, default: 20}}
        - {name: offset, in: query, schema: {type: integer, minimum: 0, maximum: 1073741824, default: 0}}
      responses:
        '200': {description: A page of scenes, content: {application/json: {schema: {$ref: '#/components/schemas/SceneList'}}}}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/scenes/{id}:
    get:
      tags: [scenes]
      operationId: getScene
      parameters: [{$ref: '#/components/parameters/SceneId'}]
      responses:
        '200': {description: The scene, content: {application/json: {schema: {$ref: '#/components/schemas/Scene'}}}}
        '404': {$ref: '#/components/responses/Error'}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/scenes/{id}/file:
    get:
      tags: [scenes]
      operationId: getSceneFile
      summary: The uploaded bytes (the owner, the admin, or a worker whose group holds a live lease on a job of the scene)
      description: >-
        A .glb scene's file is model/gltf-binary, a .gltf scene's (format gltf) model/gltf+json.
        A generator that knows only JSON answers (openapi-python-client) parses either as the
        JSON one: fetch a .glb's file as raw bytes.
      security: [{clientToken: []}, {workerToken: []}]
      parameters: [{$ref: '#/components/parameters/SceneId'}]
      responses:
        '200':
          description: The file
          content:
            model/gltf-binary: {schema: {type: string, format: binary, contentMediaType: model/gltf-binary}}
            model/gltf+json: {schema: {$ref: '#/components/schemas/GltfDocument'}}
        '404': {$ref: '#/components/responses/Error'}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/jobs:
    post:
      tags: [jobs]
      operationId: createJob
      parameters:
        - name: Idempotency-Key
          in: header
          description: A retried request with the same key answers the job it made (200) instead of a new one.
          schema: {type: string, maxLength: 200}
      requestBody:
        required: true
        content: {application/json: {schema: {$ref: '#/components/schemas/JobCreate'}}}
      responses:
        '507': {$ref: '#/components/responses/InsufficientStorage'}
        '201': {description: Queued, content: {application/json: {schema: {$ref: '#/components/schemas/Job'}}}}
        '200': {description: Replayed by Idempotency-Key, content: {application/json: {schema: {$ref: '#/components/schemas/Job'}}}}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
        '413': {$ref: '#/components/responses/Error'}
        '422': {$ref: '#/components/responses/Error'}
        '429': {$ref: '#/components/responses/TooMany'}
        '503': {$ref: '#/components/responses/Unavailable'}
    get:
      tags: [jobs]
      operationId: listJobs
      parameters:
        - {name: state, in: query, schema: {$ref: '#/components/schemas/JobState'}}
        - {name: batch, in: query, description: only the jobs of this batch, schema: {type: string, pattern: '^batch_[0-9a-f]{16}$'}}
        - name: label
          in: query
          description: 'key=value; repeatable, every one must match'
          style: form
          explode: true
          schema: {type: array, maxItems: 32, items: {type: string, pattern: '^[A-Za-z0-9._/-]{1,63}=.*$'}}
        - {name: limit, in: query, schema: {type: integer, minimum: 1, maximum: 100, default: 20}}
        - {name: offset, in: query, schema: {type: integer, minimum: 0, maximum: 1073741824, default: 0}}
      responses:
        '200': {description: Newest first, content: {application/json: {schema: {$ref: '#/components/schemas/JobList'}}}}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/jobs/{id}:
    get:
      tags: [jobs]
      operationId: getJob
      parameters: [{$ref: '#/components/parameters/JobId'}]
      responses:
        '200': {description: The job, content: {application/json: {schema: {$ref: '#/components/schemas/Job'}}}}
        '404': {$ref: '#/components/responses/Error'}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
    delete:
      tags: [jobs]
      operationId: deleteJob
      summary: Delete a job, its events and files (a running job is cancelled on the worker's next heartbeat)
      parameters: [{$ref: '#/components/parameters/JobId'}]
      responses:
        '507': {$ref: '#/components/responses/InsufficientStorage'}
        '204': {description: Deleted}
        '404': {$ref: '#/components/responses/Error'}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/jobs/{id}/cancel:
    post:
      tags: [jobs]
      operationId: cancelJob
      parameters: [{$ref: '#/components/parameters/JobId'}]
      responses:
        '507': {$ref: '#/components/responses/InsufficientStorage'}
        '200': {description: Cancelled, content: {application/json: {schema: {$ref: '#/components/schemas/Job'}}}}
        '404': {$ref: '#/components/responses/Error'}
        '409': {$ref: '#/components/responses/Error'}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/jobs/{id}/events:
    get:
      tags: [jobs]
      operationId: jobEvents
      summary: Server-sent events (state, progress, tile, tiles), from after Last-Event-ID, until the job is finished
      parameters:
        - {$ref: '#/components/parameters/JobId'}
        - {name: Last-Event-ID, in: header, schema: {type: integer, minimum: 0}}
        - {name: lastEventId, in: query, schema: {type: integer, minimum: 0}}
      responses:
        '200':
          description: 'A text/event-stream; each event is "id: N", "event: state|progress|tile|tiles", "data: <Event data JSON>"'
          content: {text/event-stream: {schema: {type: string}}}
        '400': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/jobs/{id}/preview.png:
    get:
      tags: [jobs]
      operationId: getPreview
      parameters: [{$ref: '#/components/parameters/JobId'}]
      responses:
        '200': {description: The latest preview, content: {image/png: {schema: {type: string, format: binary, contentMediaType: image/png}}}}
        '404': {$ref: '#/components/responses/Error'}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/jobs/{id}/tiles:
    get:
      tags: [jobs]
      operationId: getTiles
      summary: Every progressive tile newer than a tile version, in one TileSet body (since=0, the default, gives every tile)
      description: >-
        The latest version of each tile the worker has sent. A client that follows the
        events asks for since=<the version it has> when a tiles event announces a newer
        one, and sets its version to the reply header's version. Before the first upload
        the reply is a header with count 0 and tileSize 0.
      parameters:
        - {$ref: '#/components/parameters/JobId'}
        - {name: since, in: query, schema: {type: integer, minimum: 0, maximum: 4294967295, default: 0}}
      responses:
        '200':
          description: A TileSet (see components.schemas.TileSet); header version = the job's latest tile version
          content: {application/octet-stream: {schema: {$ref: '#/components/schemas/TileSet'}}}
        '400': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/jobs/{id}/camera:
    put:
      tags: [interactive]
      operationId: moveCamera
      summary: Move an interactive job's camera; the newest camera wins (faster updates coalesce)
      description: >-
        Stored in the job (so a worker that takes over a dead one's lease starts from it)
        and handed to the worker at its next pass, which restarts the eye accumulation only:
        the scene, BVH and photon maps stay on the GPU. Only the camera moves: a body that
        names the scene or settings (scene, settings, width, height, time, animation,
        camera) is 422 scene_fixed. The pose is validated as settings.cameraTransform is.
      parameters: [{$ref: '#/components/parameters/JobId'}]
      requestBody:
        required: true
        content: {application/json: {schema: {$ref: '#/components/schemas/CameraUpdate'}}}
      responses:
        '507': {$ref: '#/components/responses/InsufficientStorage'}
        '200': {description: 'The camera and its version (frames rendered from it carry that version as their view)', content: {application/json: {schema: {$ref: '#/components/schemas/InteractiveCamera'}}}}
        '409': {description: 'The job is not interactive, or it is finished', content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}}
        '422': {$ref: '#/components/responses/Error'}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
  /api/v1/jobs/{id}/frame:
    get:
      tags: [interactive]
      operationId: getFrame
      summary: Long-poll an interactive job's newest frame after the frame number `after`
      description: >-
        The stream of an interactive job: every tile of the image after the worker's latest
        pass, one TileSet whose header version is the frame number (ask for after=<it>
        next) and whose view is the camera version it was rendered at, so a client never
        mixes two views. The first frame after a move is coarse (pass 0: one sample per
        4x4 block, estimated from the photon maps already on the GPU, none traced) and the
        frames after it refine pass by pass (pass 1, 2, ...; a move made while a pass runs
        is served when that pass ends). A
        client that stops polling (min(--interactive-idle-seconds, 15) s) or stops moving
        the camera (--interactive-idle-seconds) ends the job: it is cancelled and its
        worker is free. Frames live in the server's memory only.
      parameters:
        - {$ref: '#/components/parameters/JobId'}
        - {name: after, in: query, schema: {type: integer, minimum: 0, default: 0}}
        - {name: wait, in: query, description: seconds to wait for a newer frame, schema: {type: integer, minimum: 0, maximum: 30, default: 10}}
      responses:
        '200': {description: A TileSet of every tile, content: {application/octet-stream: {schema: {$ref: '#/components/schemas/TileSet'}}}}
        '204': {description: No newer frame within wait}
        '409': {description: 'The job is not interactive, or it is finished', content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
  /api/v1/jobs/{id}/pick:
    post:
      tags: [interactive]
      operationId: pick
      summary: The surface point under a pixel of the interactive job's current view (for an orbit target)
      description: The worker casts the ray through the pixel's centre over its BVH; the answer waits up to 5 s for it, else 503 not_ready with Retry-After.
      parameters: [{$ref: '#/components/parameters/JobId'}]
      requestBody:
        required: true
        content: {application/json: {schema: {$ref: '#/components/schemas/PickRequest'}}}
      responses:
        '200': {description: 'hit: the point in the file''s coordinates, null when the pixel sees nothing', content: {application/json: {schema: {$ref: '#/components/schemas/PickResult'}}}}
        '409': {$ref: '#/components/responses/Error'}
        '503': {$ref: '#/components/responses/Unavailable'}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
  /api/v1/jobs/{id}/result.exr:
    get:
      tags: [jobs]
      operationId: getResultExr
      parameters: [{$ref: '#/components/parameters/JobId'}]
      responses:
        '200': {description: Linear float RGB, content: {image/x-exr: {schema: {type: string, format: binary, contentMediaType: image/x-exr}}}}
        '404': {$ref: '#/components/responses/Error'}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/jobs/{id}/result.png:
    get:
      tags: [jobs]
      operationId: getResultPng
      parameters: [{$ref: '#/components/parameters/JobId'}]
      responses:
        '200': {description: Tone-mapped sRGB, content: {image/png: {schema: {type: string, format: binary, contentMediaType: image/png}}}}
        '404': {$ref: '#/components/responses/Error'}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/batches:
    post:
      tags: [batches]
      operationId: createBatch
      summary: Queue one job per frame (every camera, listed cameras, camera transforms, or animation frames)
      parameters:
        - name: Idempotency-Key
          in: header
          description: A retried request with the same key answers the batch it made (200) instead of a new one.
          schema: {type: string, maxLength: 200}
      requestBody:
        required: true
        content: {application/json: {schema: {$ref: '#/components/schemas/BatchCreate'}}}
      responses:
        '507': {$ref: '#/components/responses/InsufficientStorage'}
        '201': {description: Queued, content: {application/json: {schema: {$ref: '#/components/schemas/Batch'}}}}
        '200': {description: Replayed by Idempotency-Key, content: {application/json: {schema: {$ref: '#/components/schemas/Batch'}}}}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
        '413': {$ref: '#/components/responses/Error'}
        '422': {$ref: '#/components/responses/Error'}
    get:
      tags: [batches]
      operationId: listBatches
      parameters:
        - {name: limit, in: query, schema: {type: integer, minimum: 1, maximum: 100, default: 20}}
        - {name: offset, in: query, schema: {type: integer, minimum: 0, default: 0}}
      responses:
        '200': {description: 'Newest first (without the job lists)', content: {application/json: {schema: {$ref: '#/components/schemas/BatchList'}}}}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/batches/{id}:
    get:
      tags: [batches]
      operationId: getBatch
      parameters: [{$ref: '#/components/parameters/BatchId'}]
      responses:
        '200': {description: 'The batch; state, counts and progress derived from its jobs', content: {application/json: {schema: {$ref: '#/components/schemas/Batch'}}}}
        '404': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
    delete:
      tags: [batches]
      operationId: deleteBatch
      summary: Delete a batch with its jobs, events and files (running frames are cancelled on their next heartbeat)
      parameters: [{$ref: '#/components/parameters/BatchId'}]
      responses:
        '507': {$ref: '#/components/responses/InsufficientStorage'}
        '204': {description: Deleted}
        '404': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/batches/{id}/cancel:
    post:
      tags: [batches]
      operationId: cancelBatch
      summary: Cancel every frame not yet finished
      parameters: [{$ref: '#/components/parameters/BatchId'}]
      responses:
        '507': {$ref: '#/components/responses/InsufficientStorage'}
        '200': {description: Cancelled, content: {application/json: {schema: {$ref: '#/components/schemas/Batch'}}}}
        '404': {$ref: '#/components/responses/Error'}
        '409': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/batches/{id}/events:
    get:
      tags: [batches]
      operationId: batchEvents
      summary: 'Server-sent events: "frame" {job, frame, state, previous} per frame state change, each followed by "progress" {state, counts, passes, passesTotal, progress} (also sent after each pass of a frame); from after Last-Event-ID, until every frame is finished'
      parameters:
        - {$ref: '#/components/parameters/BatchId'}
        - {name: Last-Event-ID, in: header, schema: {type: integer, minimum: 0}}
        - {name: lastEventId, in: query, schema: {type: integer, minimum: 0}}
      responses:
        '200':
          description: 'A text/event-stream; each event is "id: N", "event: frame|progress", "data: <JSON>"'
          content: {text/event-stream: {schema: {type: string}}}
        '400': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/batches/{id}/results:
    get:
      tags: [batches]
      operationId: getBatchResults
      parameters: [{$ref: '#/components/parameters/BatchId'}]
      responses:
        '200': {description: 'Per frame: its job, state and result URLs (null until done)', content: {application/json: {schema: {$ref: '#/components/schemas/BatchResults'}}}}
        '404': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/batches/{id}/results.zip:
    get:
      tags: [batches]
      operationId: getBatchResultsZip
      summary: 'Every finished frame''s EXR as frame-00000.exr ..., a stored (uncompressed) zip streamed file by file'
      parameters: [{$ref: '#/components/parameters/BatchId'}]
      responses:
        '200': {description: The zip, content: {application/zip: {schema: {type: string, format: binary, contentMediaType: application/zip}}}}
        '404': {$ref: '#/components/responses/Error'}
        '422': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/workers:
    post:
      tags: [workers]
      operationId: registerWorker
      security: [{workerToken: []}]
      requestBody:
        required: true
        content: {application/json: {schema: {$ref: '#/components/schemas/WorkerRegistration'}}}
      responses:
        '507': {$ref: '#/components/responses/InsufficientStorage'}
        '201': {description: Registered, content: {application/json: {schema: {$ref: '#/components/schemas/Worker'}}}}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
        '422': {$ref: '#/components/responses/Error'}
    get:
      tags: [workers]
      operationId: listWorkers
      summary: Registered workers with their state (active or quarantined) and failures, newest first
      responses:
        '200': {description: The workers, content: {application/json: {schema: {$ref: '#/components/schemas/WorkerList'}}}}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/workers/{id}/enable:
    post:
      tags: [workers]
      operationId: enableWorker
      summary: Lift a quarantine and forget the worker's failures in a row
      parameters: [{$ref: '#/components/parameters/WorkerId'}]
      responses:
        '507': {$ref: '#/components/responses/InsufficientStorage'}
        '200': {description: Enabled, content: {application/json: {schema: {$ref: '#/components/schemas/WorkerStatus'}}}}
        '404': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/worker-tokens:
    get:
      tags: [workers]
      operationId: listWorkerGroups
      summary: The worker groups of the configured worker tokens, with how many tokens each holds and how many are revoked (never a token)
      security: [{adminToken: []}]
      responses:
        '200': {description: The groups, content: {application/json: {schema: {$ref: '#/components/schemas/WorkerGroupList'}}}}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/worker-tokens/{name}/revoke:
    post:
      tags: [workers]
      operationId: revokeWorkerGroup
      summary: Revoke every token the group holds now; its workers' leases are requeued at once, without counting a failure
      description: >-
        The group's tokens answer 401 from this call on; the revocation is stored by each
        token's SHA-256, so a restart with the same flags keeps them revoked and a new token
        for the group works. Revoking again is harmless (requeuedJobs 0).
      security: [{adminToken: []}]
      parameters: [{name: name, in: path, required: true, schema: {type: string, pattern: '^[A-Za-z0-9._-]{1,64}$'}}]
      responses:
        '507': {$ref: '#/components/responses/InsufficientStorage'}
        '200': {description: Revoked, content: {application/json: {schema: {$ref: '#/components/schemas/WorkerGroupRevocation'}}}}
        '404': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/leases:
    post:
      tags: [workers]
      operationId: requestLease
      summary: Long-poll for work; 200 with a lease or 204 when none came within waitSeconds
      security: [{workerToken: []}]
      requestBody:
        required: true
        content: {application/json: {schema: {$ref: '#/components/schemas/LeaseRequest'}}}
      responses:
        '507': {$ref: '#/components/responses/InsufficientStorage'}
        '200': {description: A lease, content: {application/json: {schema: {$ref: '#/components/schemas/Lease'}}}}
        '204': {description: No work}
        '400': {$ref: '#/components/responses/Error'}
        '403':
          description: 'code forbidden: a client token (the other kind); or code worker_quarantined: the worker failed --worker-failure-limit leases in a row and may not lease until details.until (ms since the Unix epoch; Retry-After in seconds) or a client enables it'
          content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
        '422': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
  /api/v1/leases/{id}/heartbeat:
    post:
      tags: [workers]
      operationId: heartbeat
      security: [{workerToken: []}]
      parameters: [{$ref: '#/components/parameters/LeaseId'}]
      requestBody:
        required: true
        content: {application/json: {schema: {$ref: '#/components/schemas/Heartbeat'}}}
      responses:
        '507': {$ref: '#/components/responses/InsufficientStorage'}
        '200': {description: 'Extended; cancel: true when the job was cancelled', content: {application/json: {schema: {$ref: '#/components/schemas/HeartbeatReply'}}}}
        '404': {$ref: '#/components/responses/Error'}
        '409': {$ref: '#/components/responses/Error'}
        '410': {$ref: '#/components/responses/Error'}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
        '422': {$ref: '#/components/responses/Error'}
  /api/v1/leases/{id}/preview:
    put:
      tags: [workers]
      operationId: putPreview
      security: [{workerToken: []}]
      parameters: [{$ref: '#/components/parameters/LeaseId'}]
      requestBody:
        required: true
        content: {image/png: {schema: {type: string, format: binary, contentMediaType: image/png}}}
      responses:
        '507': {$ref: '#/components/responses/InsufficientStorage'}
        '204': {description: Stored; a tile event is appended}
        '400': {$ref: '#/components/responses/Error'}
        '409': {$ref: '#/components/responses/Error'}
        '410': {$ref: '#/components/responses/Error'}
        '429': {description: Too fast; wait Retry-After seconds, content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
        '422': {$ref: '#/components/responses/Error'}
  /api/v1/leases/{id}/tiles:
    post:
      tags: [workers]
      operationId: postTiles
      summary: The tiles that changed after a pass, as one TileSet; a tiles event is appended
      description: >-
        Checked strictly: the image size must be the job's, every record inside the image
        with its exact size, no tile twice, padding zero, every half finite, nothing after
        the last record; 400 otherwise, 413 for more tiles or bytes than the image holds.
        Rate-limited with the preview interval (--preview-interval-ms) per lease.
      security: [{workerToken: []}]
      parameters: [{$ref: '#/components/parameters/LeaseId'}]
      requestBody:
        required: true
        content: {application/octet-stream: {schema: {$ref: '#/components/schemas/TileSet'}}}
      responses:
        '507': {$ref: '#/components/responses/InsufficientStorage'}
        '204': {description: Stored; a tiles event is appended}
        '400': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
        '409': {$ref: '#/components/responses/Error'}
        '410': {$ref: '#/components/responses/Error'}
        '413': {$ref: '#/components/responses/Error'}
        '429': {description: 'Too fast; wait Retry-After seconds (details.retryAfterMs)', content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/leases/{id}/camera:
    get:
      tags: [workers]
      operationId: workerCamera
      summary: 'Interactive lease: long-poll the newest camera after version `after`, with the picks waiting for an answer'
      security: [{workerToken: []}]
      parameters:
        - {$ref: '#/components/parameters/LeaseId'}
        - {name: after, in: query, schema: {type: integer, minimum: 0, default: 0}}
        - {name: wait, in: query, schema: {type: integer, minimum: 0, maximum: 30, default: 0}}
      responses:
        '200': {description: A newer camera or pending picks, content: {application/json: {schema: {$ref: '#/components/schemas/InteractiveCamera'}}}}
        '204': {description: Nothing newer within wait}
        '409': {$ref: '#/components/responses/Error'}
        '410': {$ref: '#/components/responses/Error'}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
  /api/v1/leases/{id}/frame:
    post:
      tags: [workers]
      operationId: postFrame
      summary: 'Interactive lease: every tile after a pass, one TileSet whose view is the camera version it was rendered at'
      security: [{workerToken: []}]
      parameters: [{$ref: '#/components/parameters/LeaseId'}]
      requestBody:
        required: true
        content: {application/octet-stream: {schema: {$ref: '#/components/schemas/TileSet'}}}
      responses:
        '204': {description: The job's newest frame now}
        '409': {$ref: '#/components/responses/Error'}
        '410': {$ref: '#/components/responses/Error'}
        '413': {$ref: '#/components/responses/Error'}
        '422': {$ref: '#/components/responses/Error'}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
  /api/v1/leases/{id}/pick:
    post:
      tags: [workers]
      operationId: answerPick
      summary: 'Interactive lease: the hit point of a pending pick (file coordinates), or null'
      security: [{workerToken: []}]
      parameters: [{$ref: '#/components/parameters/LeaseId'}]
      requestBody:
        required: true
        content: {application/json: {schema: {$ref: '#/components/schemas/PickAnswer'}}}
      responses:
        '204': {description: Answered}
        '409': {$ref: '#/components/responses/Error'}
        '410': {$ref: '#/components/responses/Error'}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
  /api/v1/leases/{id}/view:
    put:
      tags: [workers]
      operationId: putView
      summary: 'Interactive lease: where the view starts (the job''s view field), for the client''s orbit controls'
      security: [{workerToken: []}]
      parameters: [{$ref: '#/components/parameters/LeaseId'}]
      requestBody:
        required: true
        content: {application/json: {schema: {$ref: '#/components/schemas/InteractiveView'}}}
      responses:
        '204': {description: Stored}
        '409': {$ref: '#/components/responses/Error'}
        '410': {$ref: '#/components/responses/Error'}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
  /api/v1/leases/{id}/checkpoint:
    put:
      tags: [workers]
      operationId: putCheckpoint
      description: 'An interactive job''s lease is refused with 409: interactive jobs are not checkpointed.'
      security: [{workerToken: []}]
      parameters: [{$ref: '#/components/parameters/LeaseId'}]
      requestBody:
        required: true
        description: 'Little-endian (api/checkpoint.h): "PFCK", u32 version 4, u32 width, u32 height, u32 passes, f32 photonRadius, u32 sppmLayers (0..65), f32 photonWorkPerPhoton (the eye-sample schedule''s measure, finite and >= 0), f32 evenSum[w*h*3], f32 oddSum[w*h*3], f32 sppm[sppmLayers*2*w*h*8] (SPPM per-pixel statistics). Versions 3 (no photonWorkPerPhoton) and 2 (no sppmLayers, no sppm block either) are accepted too.'
        content: {application/octet-stream: {schema: {type: string, format: binary, contentMediaType: application/octet-stream}}}
      responses:
        '507': {$ref: '#/components/responses/InsufficientStorage'}
        '200': {description: Stored, content: {application/json: {schema: {$ref: '#/components/schemas/CheckpointStored'}}}}
        '409': {$ref: '#/components/responses/Error'}
        '410': {$ref: '#/components/responses/Error'}
        '422': {$ref: '#/components/responses/Error'}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
    get:
      tags: [workers]
      operationId: getCheckpoint
      summary: The job's latest checkpoint, for a lease that resumes it
      security: [{workerToken: []}]
      parameters: [{$ref: '#/components/parameters/LeaseId'}]
      responses:
        '200': {description: The checkpoint, content: {application/octet-stream: {schema: {type: string, format: binary, contentMediaType: application/octet-stream}}}}
        '404': {$ref: '#/components/responses/Error'}
        '410': {$ref: '#/components/responses/Error'}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
        '422': {$ref: '#/components/responses/Error'}
  /api/v1/leases/{id}/result:
    put:
      tags: [workers]
      operationId: putResult
      security: [{workerToken: []}]
      parameters: [{$ref: '#/components/parameters/LeaseId'}]
      requestBody:
        required: true
        content:
          multipart/form-data: {schema: {$ref: '#/components/schemas/ResultUpload'}}
      responses:
        '507': {$ref: '#/components/responses/InsufficientStorage'}
        '204': {description: Stored; the job is done}
        '400': {$ref: '#/components/responses/Error'}
        '409': {$ref: '#/components/responses/Error'}
        '410': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
        '422': {$ref: '#/components/responses/Error'}
  /api/v1/leases/{id}/fail:
    post:
      tags: [workers]
      operationId: failLease
      summary: The worker could not render the job; it is retried elsewhere up to the retry limit
      security: [{workerToken: []}]
      parameters: [{$ref: '#/components/parameters/LeaseId'}]
      requestBody:
        required: true
        content: {application/json: {schema: {$ref: '#/components/schemas/LeaseFailure'}}}
      responses:
        '507': {$ref: '#/components/responses/InsufficientStorage'}
        '204': {description: Recorded}
        '409': {$ref: '#/components/responses/Error'}
        '410': {$ref: '#/components/responses/Error'}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
        '422': {$ref: '#/components/responses/Error'}
  /api/v1/schema/render-settings:
    get:
      tags: [health]
      operationId: getRenderSettingsSchema
      summary: The JSON Schema of RenderSettings (render_settings.schema.json), for clients that build forms from it
      security: []
      responses:
        '200':
          description: The schema
          content: {application/schema+json: {schema: {$ref: '#/components/schemas/SettingsSchemaDocument'}}}
  /healthz:
    get:
      tags: [health]
      operationId: healthz
      security: []
      responses:
        '200': {description: Alive, content: {application/json: {schema: {$ref: '#/components/schemas/Health'}}}}
  /readyz:
    get:
      tags: [health]
      operationId: readyz
      security: []
      responses:
        '200': {description: Ready, content: {application/json: {schema: {$ref: '#/components/schemas/Health'}}}}
        '503': {$ref: '#/components/responses/Error'}
  /metrics:
    get:
      tags: [health]
      operationId: metrics
      security: []
      responses:
        '200':
          description: 'Prometheus text: photonfarm_queue_depth, photonfarm_jobs{state}, photonfarm_leases_active, photonfarm_workers_registered, photonfarm_http_requests_total, photonfarm_upload_bytes_total, photonfarm_store_busy_retries_total, photonfarm_store_busy_wait_seconds_total, photonfarm_store_busy_exhausted_total, photonfarm_store_unwritable_total, photonfarm_lease_age_oldest_seconds, photonfarm_lease_age_mean_seconds, photonfarm_lease_heartbeat_age_oldest_seconds, photonfarm_lease_seconds, photonfarm_workers{state=busy|idle|stale}, photonfarm_worker_photons_per_second{worker,name}, photonfarm_worker_pass_seconds{worker,name}, photonfarm_pass_duration_seconds (histogram)'
          content: {text/plain: {schema: {type: string}}}
components:
  securitySchemes:
    clientToken: {type: http, scheme: bearer, description: 'a named client''s token: --client-token NAME=TOKEN, PHOTONFARM_CLIENT_TOKENS="alice=t1,bob=t2" (PHOTONFARM_CLIENT_TOKEN: client "default"); or the admin token (--admin-token)'}
    workerToken: {type: http, scheme: bearer, description: 'a worker group''s token: --worker-token NAME=TOKEN, PHOTONFARM_WORKER_TOKENS="gpu=t1,cpu=t2" (a bare token, and PHOTONFARM_WORKER_TOKEN: group "default")'}
    adminToken: {type: http, scheme: bearer, description: 'the admin token (--admin-token, PHOTONFARM_ADMIN_TOKEN)'}
  parameters:
    JobId: {name: id, in: path, required: true, schema: {type: string, pattern: '^job_[0-9a-f]{16}$'}}
    LeaseId: {name: id, in: path, required: true, schema: {type: string, pattern: '^lease_[0-9a-f]{24}$'}}
    SceneId: {name: id, in: path, required: true, schema: {type: string, pattern: '^[0-9a-f]{64}$'}}
    BatchId: {name: id, in: path, required: true, schema: {type: string, pattern: '^batch_[0-9a-f]{16}$'}}
    WorkerId: {name: id, in: path, required: true, schema: {type: string, pattern: '^wkr_[0-9a-f]{16}$'}}
  responses:
    Error:
      description: An error
      content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
    Unavailable:
      description: 'The server is shutting down (shutting_down) or the queue is full (queue_full): retry after Retry-After seconds'
      headers:
        Retry-After: {schema: {type: integer}}
      content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
    InsufficientStorage:
      description: 'The data directory cannot be written now (insufficient_storage: full, failing or read-only). The request changed nothing (no half-written result, checkpoint, tile or scene is visible; transactions roll back); reads are still served; the same request succeeds once the disk takes writes again: retry after Retry-After seconds'
      headers:
        Retry-After: {schema: {type: integer}}
      content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
    TooMany:
      description: 'Over a limit of this client (too_many_jobs: its queued and running jobs): retry after Retry-After seconds'
      headers:
        Retry-After: {schema: {type: integer}}
      content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
  schemas:
    Error:
      type: object
      required: [error]
      properties:
        error:
          type: object
          required: [code, message, details]
          properties:
            code: {type: string, description: 'api/error_code.h', enum: [invalid_json, unknown_field, missing_field, wrong_type, invalid_parameter, invalid_header, invalid_settings, out_of_range, limit_exceeded, invalid_label, too_many_labels, empty_body, missing_part, bad_request, http_error, method_not_allowed, invalid_scene, unknown_scene, too_large, invalid_path, invalid_zip, too_many_files, compression_ratio, symlink, nested_archive, no_scene_file, several_scene_files, unauthorized, forbidden, not_found, conflict, not_ready, job_cancelled, lease_expired, lease_ended, unknown_worker, worker_quarantined, too_many_previews, too_many_tiles, invalid_tiles, invalid_png, invalid_exr, invalid_checkpoint, too_many_jobs, queue_full, store_busy, insufficient_storage, shutting_down, unknown_batch, no_cameras, unknown_camera, no_animations, unknown_animation, invalid_frames, no_frames, too_many_frames, scene_fixed, internal]}
            message: {type: string}
            details: {description: 'null, or an object such as {"pointer": "/settings/width"} or {"fields": [...]}'}
    JobState:
      type: string
      enum: [queued, leased, running, done, failed, cancelled]
    SceneList:
      type: object
      properties:
        scenes: {type: array, items: {$ref: '#/components/schemas/Scene'}}
        nextOffset: {type: [integer, 'null']}
    Scene:
      type: object
      properties:
        id: {type: string, description: 'hex SHA-256 of the stored bytes (for a file set: of the .glb it was packed into)'}
        format: {type: string, enum: [glb, gltf]}
        bytes: {type: integer}
        triangles: {type: integer}
        materials: {type: integer}
        lights: {type: integer}
        cameras: {type: integer}
        warnings: {type: array, items: {type: string}}
        url: {type: string}
    JobCreate:
      type: object
      additionalProperties: false
      required: [scene]
      properties:
        scene: {type: string, description: a scene id from POST /api/v1/scenes}
        settings: {$ref: '#/components/schemas/RenderSettings'}
        priority: {type: integer, minimum: -100, maximum: 100, default: 0}
        name: {type: string, maxLength: 200}
        labels: {$ref: '#/components/schemas/Labels'}
        interactive:
          type: boolean
          default: false
          description: >-
            An interactive preview (PUT .../camera moves it, GET .../frame streams it): a
            worker leases it like any job and holds it while the client is connected,
            keeping the scene, BVH and photon maps on the GPU; settings.passes is the
            passes per view, after which the worker waits for the next move. It never
            completes: it ends when the client cancels or deletes it, or after
            --interactive-idle-seconds without a move (min of that and 15 s without any
            request: the stream closed). It counts against the client's active jobs, and
            only its client sees or steers it. Interactive jobs are not checkpointed: a
            worker that takes over a dead one's lease renders afresh from the newest camera.
    CameraUpdate:
      type: object
      additionalProperties: false
      properties:
        cameraTransform: {type: [array, 'null'], items: {type: number}, minItems: 16, maxItems: 16, description: 'camera-to-world in the file''s coordinates, column-major (like settings.cameraTransform); null: the settings'' camera pose'}
        yfov: {type: [number, 'null'], exclusiveMinimum: 0.001, exclusiveMaximum: 3.1, description: 'vertical field of view, radians; null: the camera''s own'}
    InteractiveCamera:
      type: object
      properties:
        version: {type: integer, description: 'how many moves made this camera (0: the settings'' camera)'}
        cameraTransform: {type: [array, 'null'], items: {type: number}}
        yfov: {type: [number, 'null']}
        picks: {type: array, description: 'worker poll only: picks waiting for an answer', items: {type: object, properties: {id: {type: integer}, x: {type: number}, y: {type: number}}}}
    InteractiveView:
      type: object
      additionalProperties: false
      required: [cameraTransform, yfov, boundsMin, boundsMax]
      properties:
        cameraTransform: {type: array, items: {type: number}, minItems: 16, maxItems: 16, description: 'the worker''s starting camera-to-world (the settings'' camera; the newest camera when it took over a dead worker''s lease), file coordinates, column-major'}
        yfov: {type: number, description: radians}
        boundsMin: {type: array, items: {type: number}, minItems: 3, maxItems: 3, description: the scene's bounds in file coordinates}
        boundsMax: {type: array, items: {type: number}, minItems: 3, maxItems: 3}
    Labels:
      description: at most 32; keys of A-Z a-z 0-9 . _ / - (1 to 63), values at most 256 characters
      type: object
      maxProperties: 32
      propertyNames: {pattern: '^[A-Za-z0-9._/-]{1,63}$'}
      additionalProperties: {type: string, maxLength: 256}
    Job:
      type: object
      properties:
        id: {type: string}
        name: {type: string}
        scene: {type: string}
        owner: {type: string, description: the client that created the job}
        state: {$ref: '#/components/schemas/JobState'}
        priority: {type: integer}
        settings: {$ref: '#/components/schemas/RenderSettings'}
        passes: {type: integer}
        passesTotal: {type: integer}
        samplesPerPixel: {type: integer}
        photonsPerPass: {type: [integer, 'null'], description: 'the photons setting; null for "auto", whose count grows with the passes'}
        checkpointPasses: {type: integer}
        failures: {type: integer}
        elapsedSeconds: {type: number}
        createdAt: {type: integer, description: ms since the Unix epoch}
        worker: {type: [string, 'null']}
        error: {type: [string, 'null']}
        errorEstimate: {type: [number, 'null'], description: reference-free relMSE from even/odd passes}
        warnings: {type: array, items: {type: string}}
        labels: {$ref: '#/components/schemas/Labels'}
        batch: {type: [string, 'null'], description: the batch this job is a frame of}
        frame: {type: [integer, 'null'], description: its frame index in the batch}
        interactive: {type: boolean}
        camera: {$ref: '#/components/schemas/InteractiveCamera', description: interactive jobs only}
        view:
          description: 'interactive jobs only: where the worker''s view starts, null until a worker leased it'
          oneOf: [{type: 'null'}, {$ref: '#/components/schemas/InteractiveView'}]
        links: {$ref: '#/components/schemas/JobLinks'}
    JobLinks:
      type: object
      additionalProperties: false
      required: [self, events]
      properties:
        self: {type: string}
        events: {type: string}
        camera: {type: string, description: interactive jobs only}
        frame: {type: string, description: interactive jobs only}
        preview: {type: string, description: once a worker uploaded a preview}
        resultExr: {type: string, description: once done}
        resultPng: {type: string, description: once done}
    JobList:
      type: object
      properties:
        jobs: {type: array, items: {$ref: '#/components/schemas/Job'}}
        nextOffset: {type: [integer, 'null']}
    BatchCreate:
      type: object
      additionalProperties: false
      required: [scene, frames]
      properties:
        scene: {type: string, description: a scene id from POST /api/v1/scenes}
        settings: {$ref: '#/components/schemas/RenderSettings'}
        priority: {type: integer, minimum: -100, maximum: 100, default: 0}
        name: {type: string, maxLength: 200}
        labels: {$ref: '#/components/schemas/Labels'}
        frames: {$ref: '#/components/schemas/FrameSpec'}
    FrameSpec:
      description: 'Exactly one kind; each frame is one job whose settings are these settings plus the frame''s override: camera, cameraTransform, or time and animation. At most --max-batch-frames (10000) frames, else 422.'
      oneOf:
        - type: object
          additionalProperties: false
          required: [cameras]
          properties:
            cameras:
              oneOf:
                - {const: all}
                - {type: array, minItems: 1, items: {type: integer, minimum: 0}, description: camera indices of the scene; repeats allowed}
        - type: object
          additionalProperties: false
          required: [transforms]
          properties:
            transforms:
              type: array
              minItems: 1
              items: {type: array, minItems: 16, maxItems: 16, items: {type: number}, description: column-major camera-to-world matrix}
        - type: object
          additionalProperties: false
          required: [animation]
          properties:
            animation: {$ref: '#/components/schemas/FrameAnimation'}
    FrameAnimation:
      type: object
      additionalProperties: false
      required: [fps]
      description: 'frames at start, start + 1/fps, ... up to end (seconds); start and end default to the span of the chosen animation (of every animation for index -1); 422 no_animations or unknown_animation when the scene has none or not that one'
      properties:
        start: {type: number}
        end: {type: number}
        fps: {type: number, exclusiveMinimum: 0}
        index: {type: integer, minimum: -1, default: -1, description: 'the glTF animation; -1: all'}
    BatchState:
      type: string
      description: 'queued: no frame started; running: some frame live and some started or finished; done, failed, cancelled: every frame so; partial: finished, mixed'
      enum: [queued, running, done, failed, cancelled, partial]
    Batch:
      type: object
      properties:
        id: {type: string}
        name: {type: string}
        scene: {type: string}
        state: {$ref: '#/components/schemas/BatchState'}
        priority: {type: integer}
        labels: {$ref: '#/components/schemas/Labels'}
        owner: {type: string, description: the client that created the batch}
        settings: {type: object, description: the settings as submitted, before each frame's override}
        frames: {type: integer}
        jobs: {type: array, items: {type: string}, description: job ids in frame order (not in listings)}
        counts: {type: object, additionalProperties: {type: integer}, description: jobs by JobState}
        passes: {type: integer}
        passesTotal: {type: integer}
        progress: {type: number, description: passes done / passes total, 0 to 1}
        elapsedSeconds: {type: number}
        createdAt: {type: integer, description: ms since the Unix epoch}
        cancelledAt: {type: [integer, 'null']}
        links: {$ref: '#/components/schemas/BatchLinks'}
    BatchLinks:
      type: object
      additionalProperties: false
      required: [self, events, results, zip, jobs]
      properties:
        self: {type: string}
        events: {type: string}
        results: {type: string}
        zip: {type: string}
        jobs: {type: string, description: the listing of the batch's jobs}
    BatchList:
      type: object
      properties:
        batches: {type: array, items: {$ref: '#/components/schemas/Batch'}}
        nextOffset: {type: [integer, 'null']}
    BatchResults:
      type: object
      properties:
        batch: {type: string}
        state: {$ref: '#/components/schemas/BatchState'}
        zip: {type: string}
        frames: {type: array, items: {$ref: '#/components/schemas/BatchResultFrame'}}
    BatchResultFrame:
      type: object
      properties:
        frame: {type: integer}
        job: {type: string}
        state: {$ref: '#/components/schemas/JobState'}
        name: {type: string, description: its file name in results.zip}
        resultExr: {type: [string, 'null']}
        resultPng: {type: [string, 'null']}
    WorkerStatus:
      type: object
      properties:
        id: {type: string}
        name: {type: string}
        eglDevice: {type: string}
        glRenderer: {type: string}
        software: {type: boolean}
        registeredAt: {type: integer}
        lastSeenAt: {type: integer}
        failures: {type: integer, description: failed or expired leases in all}
        consecutiveFailures: {type: integer, description: failed or expired leases in a row; a finished lease resets it}
        state: {type: string, enum: [active, quarantined]}
        quarantinedUntil: {type: [integer, 'null'], description: ms since the Unix epoch}
        group: {type: string, description: the group of the worker token that registered it}
    WorkerList:
      type: object
      properties:
        workers: {type: array, items: {$ref: '#/components/schemas/WorkerStatus'}}
    WorkerGroup:
      type: object
      required: [name, tokens, revokedTokens]
      properties:
        name: {type: string}
        tokens: {type: integer, description: tokens configured for the group}
        revokedTokens: {type: integer, description: of those, how many are revoked}
    WorkerGroupList:
      type: object
      required: [groups]
      properties:
        groups: {type: array, items: {$ref: '#/components/schemas/WorkerGroup'}}
    WorkerGroupRevocation:
      type: object
      required: [group, requeuedJobs]
      properties:
        group: {$ref: '#/components/schemas/WorkerGroup'}
        requeuedJobs: {type: integer, description: jobs whose lease the group's workers held, now queued again}
    WorkerRegistration:
      type: object
      additionalProperties: false
      required: [name]
      properties:
        name: {type: string, maxLength: 200}
        eglDevice: {type: string}
        glRenderer: {type: string}
        software: {type: boolean}
    Worker:
      type: object
      properties:
        id: {type: string}
        name: {type: string}
        eglDevice: {type: string}
        glRenderer: {type: string}
        software: {type: boolean}
    LeaseRequest:
      type: object
      additionalProperties: false
      required: [worker]
      properties:
        worker: {type: string}
        waitSeconds: {type: integer, minimum: 0, maximum: 30, default: 0}
    Lease:
      type: object
      properties:
        id: {type: string}
        expiresAt: {type: integer}
        ttlSeconds: {type: number}
        job: {type: object, properties: {id: {type: string}, settings: {$ref: '#/components/schemas/RenderSettings'}, passesTotal: {type: integer}}}
        scene: {type: object, properties: {id: {type: string}, format: {type: string}, url: {type: string}}}
        checkpoint:
          oneOf:
            - type: 'null'
            - {type: object, properties: {url: {type: string}, passes: {type: integer}}}
        interactive: {$ref: '#/components/schemas/InteractiveCamera', description: 'interactive jobs only: the newest camera, where a worker starts (never a checkpoint)'}
    Heartbeat:
      type: object
      additionalProperties: false
      properties:
        passes: {type: integer, minimum: 0}
        errorEstimate: {type: [number, 'null']}
        passSeconds: {type: [number, 'null'], minimum: 0, description: 'wall time of the pass just finished (for /metrics)'}
        photonsPerSecond: {type: [number, 'null'], minimum: 0, description: 'photons traced per second in that pass (for /metrics); absent for a pass that reused an earlier photon map'}
    HeartbeatReply:
      type: object
      properties:
        cancel: {type: boolean}
        expiresAt: {type: integer}
    Health:
      type: object
      properties:
        status: {type: string}
    Event:
      description: 'data of an SSE event: state {state, previous, ...}; progress {passes, passesTotal, errorEstimate, lease, startPass}; tile {x, y, width, height, passes, url} (the preview PNG); tiles {pass, version, tileSize, width, height, tiles: [[tx, ty], ...], url} (GET url for exactly these tiles and any newer)'
      type: object
    TileSet:
      description: >-
        Progressive tiles, binary, little-endian (api/tile_set.h).
        Header, 32 bytes: "PFT1", u32 width, u32 height, u32 tileSize (8..512), u32 pass,
        u32 count, u32 version (0 in an upload; the job's latest tile version in a reply),
        u32 view (the camera version an interactive job's frame was rendered at; 0 in every
        other tile set). In an interactive frame, version is the frame number and pass 0
        marks the coarse frame after a move. Then count records: u32 tx, u32 ty (tile column and row), u32 w,
        u32 h (tileSize, less in the last column and row), w*h*3 IEEE half floats (linear
        RGB radiance, row-major, top row first), zero bytes to a multiple of 4. Tile
        (tx, ty) covers pixels [tx*tileSize, tx*tileSize + w) x [ty*tileSize, ty*tileSize + h).
      type: string
      format: binary
      contentMediaType: application/octet-stream
    GltfDocument:
      description: 'a glTF 2.0 JSON document (.gltf) whose buffers and images are data URIs'
      type: object
      required: [asset]
      properties:
        asset: {type: object, required: [version], properties: {version: {type: string}}}
    SceneUpload:
      description: 'a .gltf and its files: one part named "file" per file, its filename the file''s path relative to the scene folder'
      type: object
      required: [file]
      properties:
        file: {type: array, minItems: 1, items: {type: string, format: binary, contentMediaType: application/octet-stream}}
    ResultUpload:
      type: object
      required: [exr, png]
      properties:
        exr: {type: string, format: binary, contentMediaType: image/x-exr}
        png: {type: string, format: binary, contentMediaType: image/png}
        summary: {type: object, properties: {passes: {type: integer}, errorEstimate: {type: [number, 'null']}}}
    PickRequest:
      type: object
      additionalProperties: false
      required: [x, y]
      properties:
        x: {type: number, description: 'image x in pixels, from the left edge'}
        y: {type: number, description: 'image y in pixels, from the top edge'}
    PickResult:
      type: object
      properties:
        hit: {type: [array, 'null'], items: {type: number}, minItems: 3, maxItems: 3}
    PickAnswer:
      type: object
      additionalProperties: false
      required: [id]
      properties:
        id: {type: integer, minimum: 0}
        hit: {type: [array, 'null'], items: {type: number}, minItems: 3, maxItems: 3}
    CheckpointStored:
      type: object
      properties:
        passes: {type: integer, description: the passes the stored checkpoint holds}
    LeaseFailure:
      type: object
      additionalProperties: false
      properties:
        message: {type: string, maxLength: 2000}
    SettingsSchemaDocument:
      description: 'api/render_settings.schema.json as served: a JSON Schema (draft 2020-12) document whose title is RenderSettings; components.schemas.RenderSettings is the same schema'
      type: object
      required: [title, type, properties]
      properties:
        $schema: {type: string}
        $id: {type: string}
        title: {type: string}
        description: {type: string}
        type: {type: string}
        properties: {type: object, additionalProperties: {type: object}}
    # ---- Generated from api/render_settings.schema.json by scripts/sync-openapi-settings: do not edit ----
    RenderSettings:
      title: RenderSettings
      description: "Settings of one render. Unknown keys are refused. Mirrors the table in api/render_settings.h. The frame settings (time, animation, cameraTransform: which frame of a batch this render is) are grouped in $defs/frame, applied through allOf, so forms that build one field per top-level property leave them to batches (api/openapi.yaml's copy, made by scripts/sync-openapi-settings, lists them with the others)."
      type: object
      additionalProperties: false
      properties:
        width:
          type: integer
          minimum: 1
          maximum: 16384
          default: 640
          description: "image width in pixels"
        height:
          type: integer
          minimum: 1
          maximum: 16384
          default: 480
          description: "image height in pixels"
        passes:
          type: integer
          minimum: 1
          maximum: 1000000
          default: 16
          description: "progressive passes, one sample per pixel each"
        timeLimit:
          type: number
          minimum: 0
          maximum: 604800
          default: 0
          description: "stop after this many seconds; 0 means no limit"
        seed:
          type: integer
          minimum: 0
          maximum: 4294967295
          default: 1
          description: "random seed; the same seed gives the same image"
        camera:
          type: integer
          minimum: -1
          maximum: 65535
          default: -1
          description: "glTF camera index; -1 takes the first camera or a framing default"
        maxDepth:
          type: integer
          minimum: 1
          maximum: 64
          default: 8
          description: "specular bounces an eye path may take"
        exposure:
          type: number
          minimum: -20
          maximum: 20
          default: 0
          description: "PNG exposure in stops"
        toneCurve:
          type: string
          enum: [clamp, aces]
          default: clamp
          description: "PNG tone curve"
        photons:
          type: [integer, string]
          minimum: 0
          maximum: 67108864
          pattern: "^auto$"
          default: auto
          description: "photons emitted per pass; 0 renders direct light and specular paths only; \"auto\" grows the count with the passes, from a quarter of the pixel count (bias shrinks faster while the first images come fast)"
        photonMap:
          type: string
          enum: [bitonic, stencil, counting]
          default: counting
          description: "photon grid builder: the paper's bitonic sort, its stencil routing, or an exact counting sort"
        estimator:
          type: string
          enum: [auto, sppm, progressive, knn, radius]
          default: auto
          description: "radiance estimate: auto (the plan's choice per map: sppm for a point-lit scene's caustic map, progressive for the rest), sppm (stochastic progressive photon mapping: per-pixel radii seeded from the k nearest photons, shrinking with alpha), progressive (PPPM: one scene-wide radius that shrinks every pass), k nearest photons, or a fixed radius"
        k:
          type: integer
          minimum: 1
          maximum: 64
          default: 32
          description: "photons per k-nearest-neighbour estimate (also sets the automatic radius)"
        radius:
          type: number
          minimum: 0
          maximum: 1.0e+30
          default: 0
          description: "initial (progressive) or fixed gather radius in scene units; 0 chooses it from k and the photon density"
        alpha:
          type: number
          minimum: 0.05
          maximum: 1
          default: 0.7
          description: "PPPM shrink: r_(i+1)^2 = r_i^2 (i + alpha) / (i + 1)"
        finalGather:
          type: integer
          minimum: 0
          maximum: 64
          default: 0
          description: "final-gather rays per eye hit; 0 reads the global map directly"
        coneFilter:
          type: boolean
          default: false
          description: "weight photons by a cone filter in the density estimate"
        causticMap:
          type: string
          enum: [auto, "on", "off"]
          default: auto
          description: "separate caustic map: auto builds it only when the scene has mirrors or glass"
        emissionGuide:
          type: string
          enum: [auto, all, "off"]
          default: auto
          description: "auto: directional lights (suns) learn, pass by pass, where their photons reach what the camera sees and emit most of them there (the image is the same, with less noise); all: point and spot lights too; off: every light emits uniformly"
        cameraConnections:
          type: string
          enum: [auto, "off", only]
          default: auto
          description: "auto: caustic photons that land on a diffuse surface the camera sees are also connected to the camera (a light tracer's sharp caustics), weighted against the caustic map by multiple importance sampling; off: the caustic map alone; only: the connections alone where they reach (the map keeps caustics seen through mirrors and glass)"
        targetError:
          type: number
          minimum: 0
          maximum: 1
          default: 0
          description: "stop when the reference-free relMSE estimate falls below this; 0 never stops early"
        photonBounces:
          type: integer
          minimum: 1
          maximum: 64
          default: 16
          description: "bounces a photon may take before it is dropped"
        gridCell:
          type: number
          minimum: 0
          maximum: 1.0e+30
          default: 0
          description: "photon grid cell size in scene units; 0 chooses it from the photon count"
        eyeSamplesPerMap:
          type: [integer, string]
          minimum: 1
          maximum: 16
          pattern: "^auto$"
          default: auto
          description: "eye samples per pixel each photon map serves before the next is traced; \"auto\": from the first pass's counted photon and eye work, 1 where photons are cheap (render/eye_sample_schedule.h); maps estimated by SPPM always serve 1"
        causticPhotons:
          type: [integer, string]
          minimum: 0
          maximum: 67108864
          pattern: "^auto$"
          default: auto
          description: "photons a pass emitted toward the bounding sphere of the mirrors and glass, for the caustic map only; 0 takes caustics from the regular photons; \"auto\": half of the pass's photons, 100000 at least"
        renderPasses:
          type: array
          items:
            type: string
            enum: [depth, normal, position, albedo, denoisingNormal, objectIndex, materialIndex]
          uniqueItems: true
          default: []
          description: "extra passes written beside the image in one multilayer EXR with Blender's channel names (docs/render_passes.md), each read at the eye ray's first hit and computed only when listed: depth (camera-space z, Depth.Z), normal and position (world space, Normal.XYZ, Position.XYZ), albedo (the base colour where the path leaves mirrors and glass, Denoising Albedo.RGB), denoisingNormal (the shading normal there, Denoising Normal.XYZ), objectIndex and materialIndex (the glTF node and material, IndexOB.X, IndexMA.X); empty: the image alone, as before"
        environment:
          type: string
          maxLength: 4096
          default: ""
          description: "environment light (docs/environment_light.md): empty keeps the scene's own (its PHOTONFARM_lights_environment extension) or none; \"r,g,b\" is a constant radiance in W/(m^2 sr) (three finite numbers >= 0); anything else is an equirectangular image file (.hdr, .exr) on the machine that renders (photonfarm render; farm workers accept colours only). Replaces the scene's environment"
        environmentStrength:
          type: number
          minimum: 0
          maximum: 1000000
          default: 1
          description: "multiplies the environment's strength (the scene's, or the one 'environment' gives)"
        environmentRotation:
          type: number
          minimum: -3600
          maximum: 3600
          default: 0
          description: "degrees about +y added to the environment's rotation, as Blender's Mapping node's Z rotation"
        time:
          type: [number, "null"]
          minimum: 0
          maximum: 1000000000.0
          default: null
          description: "animation time in seconds at which the glTF animations are evaluated (clamped to each animation's keyframes); absent or null renders the scene at rest, with no animation applied"
        animation:
          type: integer
          minimum: -1
          maximum: 65535
          default: -1
          description: "glTF animation index evaluated at time; -1 plays every animation in the file together. An index beyond the scene's animations is a scene error"
        cameraTransform:
          type: [array, "null"]
          items:
            type: number
          minItems: 16
          maxItems: 16
          default: null
          description: "camera-to-world matrix, 16 numbers in column-major order like a glTF node matrix (the camera looks down -z, +y up); a rotation and translation with an optional uniform scale. Replaces the selected camera's pose and keeps its projection (the framing camera's when the scene has none); absent or null keeps the camera's own pose"
        yfov:
          type: [number, "null"]
          minimum: 0.001
          maximum: 3.1
          default: null
          description: "vertical field of view in radians, replacing the selected camera's (what an interactive view zoomed to); absent or null keeps the camera's own. The image's aspect ratio stays width / height"
    # ---- End of the generated copy of api/render_settings.schema.json ----
