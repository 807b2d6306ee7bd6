// The job fields of api/openapi.yaml the page reads and writes, named once: each object
// maps a schema's properties to their wire names (JobCreate, Job, JobLinks), and
// Contract.WebNamesAreTheSpecsFields (tests/unit/api/contract_test.cpp) compares every
// object here with its schema, as api/job_contract.h's lists are. Read a field as
// job[Job.passesTotal], write one as body[JobCreate.priority].

export const JobCreate = Object.freeze({
  scene: 'scene',
  settings: 'settings',
  priority: 'priority',
  name: 'name',
  labels: 'labels',
  interactive: 'interactive',
});

export const Job = Object.freeze({
  id: 'id',
  name: 'name',
  scene: 'scene',
  owner: 'owner',
  state: 'state',
  priority: 'priority',
  settings: 'settings',
  passes: 'passes',
  passesTotal: 'passesTotal',
  samplesPerPixel: 'samplesPerPixel',
  photonsPerPass: 'photonsPerPass',
  checkpointPasses: 'checkpointPasses',
  failures: 'failures',
  elapsedSeconds: 'elapsedSeconds',
  createdAt: 'createdAt',
  worker: 'worker',
  error: 'error',
  errorEstimate: 'errorEstimate',
  warnings: 'warnings',
  labels: 'labels',
  batch: 'batch',
  frame: 'frame',
  interactive: 'interactive',
  camera: 'camera',
  view: 'view',
  links: 'links',
});

export const JobLinks = Object.freeze({
  self: 'self',
  events: 'events',
  camera: 'camera',
  frame: 'frame',
  preview: 'preview',
  resultExr: 'resultExr',
  resultPng: 'resultPng',
});
