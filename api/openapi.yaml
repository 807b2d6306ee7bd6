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
    Limits answer 429 (a client's active jobs) or 503 (the queue is full, or the server is
    shutting down), both with Retry-After.
    The server also serves the browser client (the files of web/, or --web DIR) at "/"
    as static files; those are not API routes and are not listed here.
servers:
  - url: http://127.0.0.1:8080
security:
  - clientToken: []
tags:
  - name: scenes
  - name: jobs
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
          model/gltf-binary: {schema: {type: string, format: binary}}
          model/gltf+json: {schema: {type: string, format: binary}}
          application/octet-stream: {schema: {type: string, format: binary}}
          application/zip: {schema: {type: string, format: binary}}
          multipart/form-data:
            schema:
              type: object
              required: [file]
              properties:
                file: {type: array, minItems: 1, items: {type: string, format: binary}}
      responses:
        '201': {description: Stored, content: {application/json: {schema: {$ref: '#/components/schemas/Scene'}}}}
        '200': {description: Already stored (same content hash, or the same file set), content: {application/json: {schema: {$ref: '#/components/schemas/Scene'}}}}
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
      summary: The uploaded bytes (client or worker token)
      security: [{clientToken: []}, {workerToken: []}]
      parameters: [{$ref: '#/components/parameters/SceneId'}]
      responses:
        '200':
          description: The file
          content:
            model/gltf-binary: {schema: {type: string, format: binary}}
            model/gltf+json: {schema: {type: string, format: binary}}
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
      summary: Server-sent events (state, progress, tile), from after Last-Event-ID, until the job is finished
      parameters:
        - {$ref: '#/components/parameters/JobId'}
        - {name: Last-Event-ID, in: header, schema: {type: integer, minimum: 0}}
        - {name: lastEventId, in: query, schema: {type: integer, minimum: 0}}
      responses:
        '200':
          description: 'A text/event-stream; each event is "id: N", "event: state|progress|tile", "data: <Event data JSON>"'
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
        '200': {description: The latest preview, content: {image/png: {schema: {type: string, format: binary}}}}
        '404': {$ref: '#/components/responses/Error'}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
  /api/v1/jobs/{id}/result.exr:
    get:
      tags: [jobs]
      operationId: getResultExr
      parameters: [{$ref: '#/components/parameters/JobId'}]
      responses:
        '200': {description: Linear float RGB, content: {image/x-exr: {schema: {type: string, format: binary}}}}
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
        '200': {description: Tone-mapped sRGB, content: {image/png: {schema: {type: string, format: binary}}}}
        '404': {$ref: '#/components/responses/Error'}
        '400': {$ref: '#/components/responses/Error'}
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
        '201': {description: Registered, content: {application/json: {schema: {$ref: '#/components/schemas/Worker'}}}}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
        '422': {$ref: '#/components/responses/Error'}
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
        '200': {description: A lease, content: {application/json: {schema: {$ref: '#/components/schemas/Lease'}}}}
        '204': {description: No work}
        '400': {$ref: '#/components/responses/Error'}
        '422': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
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
        content: {image/png: {schema: {type: string, format: binary}}}
      responses:
        '204': {description: Stored; a tile event is appended}
        '400': {$ref: '#/components/responses/Error'}
        '409': {$ref: '#/components/responses/Error'}
        '410': {$ref: '#/components/responses/Error'}
        '429': {description: Too fast; wait Retry-After seconds, content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}}
        '401': {$ref: '#/components/responses/Error'}
        '403': {$ref: '#/components/responses/Error'}
        '404': {$ref: '#/components/responses/Error'}
        '422': {$ref: '#/components/responses/Error'}
  /api/v1/leases/{id}/checkpoint:
    put:
      tags: [workers]
      operationId: putCheckpoint
      security: [{workerToken: []}]
      parameters: [{$ref: '#/components/parameters/LeaseId'}]
      requestBody:
        required: true
        description: 'Little-endian: "PFCK", u32 version 1, u32 width, u32 height, u32 passes, f32 evenSum[w*h*3], f32 oddSum[w*h*3]'
        content: {application/octet-stream: {schema: {type: string, format: binary}}}
      responses:
        '200': {description: Stored, content: {application/json: {schema: {type: object, properties: {passes: {type: integer}}}}}}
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
        '200': {description: The checkpoint, content: {application/octet-stream: {schema: {type: string, format: binary}}}}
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
          multipart/form-data:
            schema:
              type: object
              required: [exr, png]
              properties:
                exr: {type: string, format: binary}
                png: {type: string, format: binary}
                summary: {type: object, properties: {passes: {type: integer}, errorEstimate: {type: [number, 'null']}}}
      responses:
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
        content: {application/json: {schema: {type: object, additionalProperties: false, properties: {message: {type: string, maxLength: 2000}}}}}
      responses:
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
          content: {application/schema+json: {schema: {type: object}}}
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
          description: 'Prometheus text: photonfarm_queue_depth, photonfarm_jobs{state}, photonfarm_leases_active, photonfarm_workers_registered, photonfarm_http_requests_total, photonfarm_upload_bytes_total'
          content: {text/plain: {schema: {type: string}}}
components:
  securitySchemes:
    clientToken: {type: http, scheme: bearer, description: 'a named client''s token: --client-token NAME=TOKEN, PHOTONFARM_CLIENT_TOKENS="alice=t1,bob=t2" (PHOTONFARM_CLIENT_TOKEN: client "default"); or the admin token (--admin-token)'}
    workerToken: {type: http, scheme: bearer, description: 'PHOTONFARM_WORKER_TOKEN / --worker-token'}
  parameters:
    JobId: {name: id, in: path, required: true, schema: {type: string, pattern: '^job_[0-9a-f]{16}$'}}
    LeaseId: {name: id, in: path, required: true, schema: {type: string, pattern: '^lease_[0-9a-f]{24}$'}}
    SceneId: {name: id, in: path, required: true, schema: {type: string, pattern: '^[0-9a-f]{64}$'}}
  responses:
    Error:
      description: An error
      content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
    Unavailable:
      description: 'The server is shutting down (shutting_down) or the queue is full (queue_full): retry after Retry-After seconds'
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
            code: {type: string, examples: [invalid_json, unknown_field, invalid_settings, out_of_range, limit_exceeded, invalid_scene, too_large, unauthorized, forbidden, not_found, conflict, lease_expired, lease_ended, too_many_previews, internal, invalid_path, invalid_zip, too_many_files, compression_ratio, symlink, nested_archive, no_scene_file, several_scene_files, too_many_jobs, queue_full, shutting_down]}
            message: {type: string}
            details: {description: 'null, or an object such as {"pointer": "/settings/width"} or {"fields": [...]}'}
    RenderSettings:
      $ref: 'render_settings.schema.json'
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
        photonsPerPass: {type: integer}
        checkpointPasses: {type: integer}
        failures: {type: integer}
        elapsedSeconds: {type: number}
        createdAt: {type: integer, description: ms since the Unix epoch}
        worker: {type: [string, 'null']}
        error: {type: [string, 'null']}
        errorEstimate: {type: [number, 'null'], description: reference-free relMSE from even/odd passes}
        warnings: {type: array, items: {type: string}}
        links: {type: object, additionalProperties: {type: string}}
    JobList:
      type: object
      properties:
        jobs: {type: array, items: {$ref: '#/components/schemas/Job'}}
        nextOffset: {type: [integer, 'null']}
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
    Heartbeat:
      type: object
      additionalProperties: false
      properties:
        passes: {type: integer, minimum: 0}
        errorEstimate: {type: [number, 'null']}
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
      description: 'data of an SSE event: state {state, previous, ...}; progress {passes, passesTotal, errorEstimate, lease, startPass}; tile {x, y, width, height, passes, url}'
      type: object
