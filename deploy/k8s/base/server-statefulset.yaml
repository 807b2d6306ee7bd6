# The server: exactly one replica (SQLite in /data is single-writer), its data on a PVC.
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: photonfarm-server
  labels:
    app.kubernetes.io/name: photonfarm-server
    app.kubernetes.io/component: server
spec:
  replicas: 1
  serviceName: photonfarm-server-headless
  podManagementPolicy: OrderedReady
  updateStrategy:
    type: RollingUpdate
  selector:
    matchLabels:
      app.kubernetes.io/name: photonfarm-server
  template:
    metadata:
      labels:
        app.kubernetes.io/name: photonfarm-server
        app.kubernetes.io/component: server
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "8080"
        prometheus.io/path: /metrics
    spec:
      terminationGracePeriodSeconds: 30
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        fsGroupChangePolicy: OnRootMismatch
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: server
          image: photonfarm-server
          imagePullPolicy: IfNotPresent
          args:
            - --host
            - 0.0.0.0
            - --data
            - /data
            - --lease-seconds
            - $(PHOTONFARM_LEASE_SECONDS)
          envFrom:
            - configMapRef:
                name: photonfarm-config
            - secretRef:
                name: photonfarm-tokens
          ports:
            - name: http
              containerPort: 8080
              protocol: TCP
          startupProbe:
            httpGet:
              path: /healthz
              port: http
            periodSeconds: 2
            failureThreshold: 30
          readinessProbe:
            httpGet:
              path: /readyz
              port: http
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 3
          livenessProbe:
            httpGet:
              path: /healthz
              port: http
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 6
          resources:
            requests:
              cpu: 500m
              memory: 512Mi
            limits:
              memory: 2Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: data
              mountPath: /data
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: tmp
          emptyDir:
            sizeLimit: 1Gi
  volumeClaimTemplates:
    - metadata:
        name: data
      spec:
        accessModes: ["ReadWriteOnce"]
        # storageClassName: fast-ssd   # set in an overlay; the cluster default is used otherwise
        resources:
          requests:
            storage: 50Gi
