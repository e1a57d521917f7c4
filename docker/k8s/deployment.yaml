# The planning service on Kubernetes (README.md, "Deploying on Kubernetes"): kubectl apply -f docker/k8s/
apiVersion: apps/v1
kind: Deployment
metadata:
  name: pushmog-server
  labels:
    app.kubernetes.io/name: pushmog-server
    app.kubernetes.io/part-of: pushmog
spec:
  # No replicas: the HorizontalPodAutoscaler (hpa.yaml) owns the count, and a re-apply would reset it.
  selector:
    matchLabels:
      app.kubernetes.io/name: pushmog-server
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxUnavailable: 0
      maxSurge: 1
  template:
    metadata:
      labels:
        app.kubernetes.io/name: pushmog-server
        app.kubernetes.io/part-of: pushmog
    spec:
      automountServiceAccountToken: false
      # SIGTERM: /readyz turns 503, requests in flight finish, idle keep-alive connections are closed
      # (docs/http-api.md, Operation). The preStop sleep comes first so that the Service has
      # taken the pod out of its endpoints before the server stops accepting.
      terminationGracePeriodSeconds: 30
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: server
          image: pushmog-server:0.1.0
          ports:
            - name: http
              containerPort: 8080
          env:
            # The image's default, repeated so that the port, the probes and the Service agree in one file.
            - name: PUSHMOG_PORT
              value: "8080"
            # About the CPU limit: one request more is a 429 with Retry-After at once (pushmog-cell retries
            # it) rather than a queue behind a saturated pod; the HPA adds pods as the CPU fills.
            - name: PUSHMOG_MAX_INFLIGHT
              value: "2"
            # Optional: without the Secret the service is open (README.md, "Deploying on Kubernetes").
            - name: PUSHMOG_TOKEN
              valueFrom:
                secretKeyRef:
                  name: pushmog-server-token
                  key: token
                  optional: true
          # Measured: 50 MB idle, 90 MB at peak for a 1280x720 image, 270 MB for the largest image the
          # server decodes (--max-image-pixels); two in flight fit the limit.
          resources:
            requests:
              cpu: "1"
              memory: 256Mi
            limits:
              cpu: "2"
              memory: 1Gi
          # The probes need no token, whatever the Secret says.
          readinessProbe:
            httpGet:
              path: /readyz
              port: http
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          livenessProbe:
            httpGet:
              path: /livez
              port: http
            periodSeconds: 10
            timeoutSeconds: 2
            failureThreshold: 3
          lifecycle:
            preStop:
              exec:
                command: ["sleep", "5"]
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
